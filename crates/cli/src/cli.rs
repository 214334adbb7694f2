//! The command-line interface: argument definitions and dispatch.

use crate::CliError;
use crate::report::{Format, run_scene};
use crate::scene_io::load_scene;
use crate::sweep::{Axis, SweepSpec, run_sweep};
use clap::{Parser, Subcommand};
use std::io::Write as _;
use std::path::PathBuf;

/// Steady granular flows on vibrating bumpy beds and inclines (Chapter 4), from TOML scenes.
#[derive(Debug, Parser)]
#[command(name = "granbc", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Solve a scene: every steady flow, its scalars and profiles.
    Run {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Write files into this folder instead of printing a summary.
        #[arg(long)]
        out: Option<PathBuf>,
        /// File format with --out.
        #[arg(long, value_enum, default_value_t = Format::Csv)]
        format: Format,
        /// Also write SVG plots of nu, w and u against Y (with --out).
        #[arg(long)]
        plot: bool,
    },
    /// Sweep one or two scene parameters and tabulate the scalars of every steady flow.
    Sweep {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Dotted scene key of the first parameter, e.g. flow.phi_deg, vibration.alpha.
        #[arg(long)]
        param: String,
        /// First value.
        #[arg(long, allow_negative_numbers = true)]
        from: f64,
        /// Last value.
        #[arg(long, allow_negative_numbers = true)]
        to: f64,
        /// Number of values (including both ends).
        #[arg(long)]
        steps: usize,
        /// Log-spaced values.
        #[arg(long)]
        log: bool,
        /// Dotted scene key of a second parameter (the grid is the product).
        #[arg(long, requires_all = ["from2", "to2", "steps2"])]
        param2: Option<String>,
        /// First value of the second parameter.
        #[arg(long, allow_negative_numbers = true)]
        from2: Option<f64>,
        /// Last value of the second parameter.
        #[arg(long, allow_negative_numbers = true)]
        to2: Option<f64>,
        /// Number of values of the second parameter.
        #[arg(long)]
        steps2: Option<usize>,
        /// Log-spaced values of the second parameter.
        #[arg(long)]
        log2: bool,
        /// KEY=TOTAL: set KEY to TOTAL minus the first parameter at every point (e.g.
        /// vibration.vt2=3 while sweeping vibration.vn2).
        #[arg(long)]
        complement: Option<String>,
        /// KEY: set KEY equal to the first parameter at every point (repeatable; e.g.
        /// material.e_w while sweeping material.e).
        #[arg(long)]
        same: Vec<String>,
        /// Write sweep.csv / sweep.json into this folder (default: the table on stdout).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Table format.
        #[arg(long, value_enum, default_value_t = Format::Csv)]
        format: Format,
        /// Hide the progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Show the model terms a scene activates and the solver settings.
    Describe {
        /// The scene file (TOML).
        scene: PathBuf,
    },
}

fn stdout(text: &str) -> Result<(), CliError> {
    std::io::stdout()
        .write_all(text.as_bytes())
        .map_err(|source| CliError::Io {
            path: PathBuf::from("<stdout>"),
            source,
        })
}

/// Runs a parsed command, writing to stdout (and the progress bar to stderr).
///
/// # Errors
/// Every [`CliError`]; [`CliError::exit_code`] gives the process exit code.
pub fn execute(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run {
            scene,
            out,
            format,
            plot,
        } => {
            let doc = load_scene(&scene)?;
            let report = run_scene(&doc.scene)?;
            match out {
                Some(dir) => {
                    for f in report.write(&dir, format, plot)? {
                        eprintln!("wrote {}", f.display());
                    }
                    Ok(())
                }
                None if plot => Err(CliError::Sweep("--plot needs --out DIR".into())),
                None => match format {
                    Format::Json => stdout(&report.json()?),
                    Format::Csv => stdout(&report.summary()),
                },
            }
        }
        Command::Sweep {
            scene,
            param,
            from,
            to,
            steps,
            log,
            param2,
            from2,
            to2,
            steps2,
            log2,
            complement,
            same,
            out,
            format,
            quiet,
        } => {
            let doc = load_scene(&scene)?;
            let mut axes = vec![Axis {
                key: param,
                from,
                to,
                steps,
                log,
            }];
            if let (Some(key), Some(from), Some(to), Some(steps)) = (param2, from2, to2, steps2) {
                axes.push(Axis {
                    key,
                    from,
                    to,
                    steps,
                    log: log2,
                });
            }
            let complement = match complement {
                None => None,
                Some(c) => {
                    let (k, t) = c
                        .split_once('=')
                        .ok_or_else(|| CliError::Sweep(format!("--complement takes KEY=TOTAL, got `{c}`")))?;
                    let t: f64 = t
                        .trim()
                        .parse()
                        .map_err(|_| CliError::Sweep(format!("--complement total `{t}` is not a number")))?;
                    Some((k.trim().to_string(), t))
                }
            };
            let spec = SweepSpec {
                axes,
                complement,
                same,
            };
            let table = run_sweep(&doc, &spec, !quiet)?;
            match out {
                Some(dir) => {
                    for f in table.write(&dir, format)? {
                        eprintln!("wrote {}", f.display());
                    }
                    Ok(())
                }
                None => stdout(&table.text(format)?),
            }
        }
        Command::Describe { scene } => {
            let doc = load_scene(&scene)?;
            stdout(&doc.scene.describe()?)
        }
    }
}
