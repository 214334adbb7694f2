//! The command-line interface: argument definitions and dispatch.

use crate::CliError;
use crate::app::{AppVisitor, Application, Report, with_application};
use crate::report::Format;
use crate::scene_io::{parse_scene, read_scene};
use crate::sweep::{Axis, SweepSpec, run_sweep};
use clap::{Parser, Subcommand};
use std::io::Write as _;
use std::path::PathBuf;

/// Granular flows at vibrating surfaces from TOML scenes; a scene names its application
/// (`application = "incline"`: steady flows on vibrating bumpy beds and inclines, Chapter 4).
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
        /// Output format: with --out the files written (default csv); without, what is printed
        /// on stdout (default: a readable summary; csv: the scalar table; json: the JSON object).
        #[arg(long, value_enum)]
        format: Option<Format>,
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
    /// The steady range in phi at the scene's hold-up (or its fixed w_top): both ends by
    /// continuation, each with its criterion, tolerance and the flow there.
    #[command(after_help = RANGE_HELP)]
    Range {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Output format (default: a readable summary; csv: the ends as a table; json: the
        /// whole report).
        #[arg(long, value_enum)]
        format: Option<Format>,
    },
    /// Follow the scene's solution family in one parameter through its folds (continuation).
    #[command(after_help = BRANCH_HELP)]
    Branch {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Dotted scene key to follow: flow.m_t (the hold-up against w_top, Fig. 4.8) or
        /// flow.phi_deg.
        #[arg(long)]
        param: String,
        /// Write branch.csv + folds.csv (or branch.json) into this folder (default: the table
        /// on stdout).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Table format.
        #[arg(long, value_enum, default_value_t = Format::Csv)]
        format: Format,
        /// Also write branch.svg (with --out).
        #[arg(long)]
        plot: bool,
    },
}

/// `granbc range --help` epilogue.
const RANGE_HELP: &str = "Examples (scenes in examples/):
  granbc range examples/fig4_09_three_flows.toml
      m_t = 6.6: lower end a fold (flows #2, #3 merge), upper end where the flow deepens without bound
  granbc range examples/range/fig4_06_cold_range.toml --format json
      w_top = 1e-3 (the cold flows of Figs 4.6, 4.7): the fold phi_exist, phi at beta = 2, phi_max";

/// `granbc branch --help` epilogue.
const BRANCH_HELP: &str = "Examples (scenes in examples/):
  granbc branch examples/fig4_08_incline_free_surface.toml --param flow.m_t --out out/fig4_08 --plot
      Fig. 4.8: m_t against w_top at phi = 13.5 deg, its two folds in folds.csv
  granbc branch examples/fig4_09_three_flows.toml --param flow.phi_deg --format json
      the flows of hold-up 6.6 against phi, through the folds that end the steady range";

fn stdout(text: &str) -> Result<(), CliError> {
    std::io::stdout()
        .write_all(text.as_bytes())
        .map_err(|source| CliError::Io {
            path: PathBuf::from("<stdout>"),
            source,
        })
}

/// `granbc run` for the application of the scene.
struct RunVisit {
    text: String,
    out: Option<PathBuf>,
    format: Option<Format>,
    plot: bool,
}

impl AppVisitor for RunVisit {
    type Output = Result<(), CliError>;
    fn visit<A: Application>(self) -> Result<(), CliError> {
        let doc = parse_scene::<A>(&self.text)?;
        let report = A::run(&doc.scene)?;
        match self.out {
            Some(dir) => {
                for f in report.write(&dir, self.format.unwrap_or(Format::Csv), self.plot)? {
                    eprintln!("wrote {}", f.display());
                }
                Ok(())
            }
            None if self.plot => Err(CliError::Run("--plot needs --out DIR (plots are files)".into())),
            None => match self.format {
                Some(Format::Json) => stdout(&crate::report::to_json(&report)?),
                Some(Format::Csv) => stdout(&report.csv()),
                None => stdout(&report.summary()),
            },
        }
    }
}

/// `granbc sweep` for the application of the scene.
struct SweepVisit {
    text: String,
    spec: SweepSpec,
    out: Option<PathBuf>,
    format: Format,
    progress: bool,
}

impl AppVisitor for SweepVisit {
    type Output = Result<(), CliError>;
    fn visit<A: Application>(self) -> Result<(), CliError> {
        let doc = parse_scene::<A>(&self.text)?;
        let table = run_sweep(&doc, &self.spec, self.progress)?;
        match self.out {
            Some(dir) => {
                for f in table.write(&dir, self.format)? {
                    eprintln!("wrote {}", f.display());
                }
            }
            None => stdout(&table.text(self.format)?)?,
        }
        // The table is written either way; a sweep in which no point has a solution fails.
        match table.failure_summary() {
            Some(summary) => Err(CliError::NoPointSolved(summary)),
            None => Ok(()),
        }
    }
}

/// `granbc describe` for the application of the scene.
struct DescribeVisit {
    text: String,
}

impl AppVisitor for DescribeVisit {
    type Output = Result<(), CliError>;
    fn visit<A: Application>(self) -> Result<(), CliError> {
        let doc = parse_scene::<A>(&self.text)?;
        stdout(&A::describe(&doc.scene)?)
    }
}

impl Cli {
    /// True when the command's output is JSON (`--format json`): a failure is then also
    /// printed as a JSON object on stdout ([`CliError::json`]).
    pub fn wants_json(&self) -> bool {
        match &self.command {
            Command::Run { format, .. } => *format == Some(Format::Json),
            Command::Sweep { format, .. } => *format == Format::Json,
            Command::Describe { .. } => false,
            Command::Range { format, .. } => *format == Some(Format::Json),
            Command::Branch { format, .. } => *format == Format::Json,
        }
    }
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
            let (text, name) = read_scene(&scene)?;
            with_application(
                &name,
                RunVisit {
                    text,
                    out,
                    format,
                    plot,
                },
            )?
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
            let (text, name) = read_scene(&scene)?;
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
            with_application(
                &name,
                SweepVisit {
                    text,
                    spec,
                    out,
                    format,
                    progress: !quiet,
                },
            )?
        }
        Command::Describe { scene } => {
            let (text, name) = read_scene(&scene)?;
            with_application(&name, DescribeVisit { text })?
        }
        Command::Range { scene, format } => {
            let (text, name) = read_scene(&scene)?;
            stdout(&with_application(
                &name,
                crate::range::RangeVisit { text, format },
            )??)
        }
        Command::Branch {
            scene,
            param,
            out,
            format,
            plot,
        } => {
            let (text, name) = read_scene(&scene)?;
            let visit = crate::branch::BranchVisit {
                text,
                param,
                out,
                format,
                plot,
            };
            match with_application(&name, visit)?? {
                Some(table) => stdout(&table),
                None => Ok(()),
            }
        }
    }
}
