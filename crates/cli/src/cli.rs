//! The command-line interface: argument definitions and dispatch.

use crate::CliError;
use crate::app::{AppVisitor, Application, Report, with_application};
use crate::report::Format;
use crate::scene_io::{parse_scene, read_scene, scene_values, sweepable_keys};
use crate::sweep::{Axis, SweepSpec, ZeroConfig, ZeroRequest, run_sweep};
use clap::{Parser, Subcommand};
use std::io::Write as _;
use std::path::PathBuf;

/// Granular flows at vibrating surfaces from TOML scenes; a scene names its application
/// (`application = "incline"`: steady flows on vibrating bumpy beds and inclines, Chapter 4;
/// `application = "sieve"`: draining of monosized beds through vibrating sieves, Chapter 6;
/// `application = "sieve-binary"`: segregation and sieving of binary mixtures, Chapter 7).
#[derive(Debug, Parser)]
#[command(name = "granbc", version, about, after_help = help_text(HelpFor::Top))]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
// Parsed once per process: the size of the `sweep` variant costs nothing, and boxing its
// fields would only obscure the clap definitions.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Solve a scene: every steady flow, its scalars and profiles.
    #[command(after_help = help_text(HelpFor::Run))]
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
    #[command(after_help = help_text(HelpFor::Sweep))]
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
        /// SCALAR[,SCALAR…]: locate where these scalar columns cross zero along --param
        /// (repeatable or a comma list), per flow label, refined by Brent on the parameter;
        /// a crossings table follows the sweep table (crossings.csv with --out, `crossings`
        /// in the JSON).
        #[arg(long, value_delimiter = ',')]
        zero: Vec<String>,
        /// Brent's tolerance on the parameter for --zero: final bracket half-width at most
        /// TOL·max(1, |x|) [default: 1e-6; allowed 1e-15 to 0.1].
        #[arg(long, requires = "zero")]
        zero_tol: Option<f64>,
        /// Bound on Brent's iterations (each one solve) per crossing [default: 100; allowed 1
        /// to 1000].
        #[arg(long, requires = "zero")]
        zero_max_iterations: Option<usize>,
        /// Also write SVG plots of scalars against --param (with --out): plot_SCALAR.svg, one
        /// line per flow label (and per value of --param2).
        #[arg(long)]
        plot: bool,
        /// SCALAR[,SCALAR…]: the scalars --plot draws [default: the first four scalar columns
        /// that vary over the sweep].
        #[arg(long, value_delimiter = ',', requires = "plot")]
        plot_y: Vec<String>,
    },
    /// Show the model terms a scene activates, the units, every scene value (marked as set
    /// in the file or a default) and the solver settings.
    #[command(after_help = help_text(HelpFor::Describe))]
    Describe {
        /// The scene file (TOML).
        scene: PathBuf,
    },
    /// The steady range in phi at the scene's hold-up (or its fixed w_top): both ends by
    /// continuation, each with its criterion, tolerance and the flow there.
    #[command(after_help = help_text(HelpFor::Range))]
    Range {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Output format (default: a readable summary; csv: the ends as a table; json: the
        /// whole report).
        #[arg(long, value_enum)]
        format: Option<Format>,
    },
    /// Follow the scene's solution family in one parameter through its folds (continuation).
    #[command(after_help = help_text(HelpFor::Branch))]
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
    /// The value of one vibration parameter that drains fastest (maximizes the flow rate
    /// m_dot at the scene's hold-up), by a bracketed maximizer with its tolerance.
    #[command(after_help = help_text(HelpFor::Optimize))]
    Optimize {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Dotted scene key to optimize: vibration.statistical.alpha (alpha_opt in [0.05, 10])
        /// or vibration.statistical.vn2 (the optimum V_n^2 in [0, 3], V_t^2 = 3 - V_n^2,
        /// V_tau^2 = 0); `vibration.alpha`, `vibration.vn2` for short.
        #[arg(long)]
        param: String,
        /// Output format (default: a readable summary; csv: one row; json: the whole report).
        #[arg(long, value_enum)]
        format: Option<Format>,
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
    zero: Option<ZeroRequest>,
    /// `Some` with `--plot`: the columns asked for (empty: the default ones).
    plot: Option<Vec<String>>,
}

impl AppVisitor for SweepVisit {
    type Output = Result<(), CliError>;
    fn visit<A: Application>(self) -> Result<(), CliError> {
        let doc = parse_scene::<A>(&self.text)?;
        // Refuse a bad request before the sweep's solves are spent.
        if let Some(z) = &self.zero {
            z.validate::<A>()?;
        }
        if self.plot.is_some() && self.out.is_none() {
            return Err(CliError::Sweep("--plot needs --out DIR (plots are files)".into()));
        }
        let mut table = run_sweep(&doc, &self.spec, self.progress)?;
        if let Some(z) = &self.zero {
            table.locate_zeros(&doc, &self.spec, z)?;
        }
        match self.out {
            Some(dir) => {
                let columns = self.plot.map(|c| {
                    if c.is_empty() {
                        table.default_plot_columns()
                    } else {
                        c
                    }
                });
                for f in table.write_with(&dir, self.format, columns.as_deref())? {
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
        let mut text = A::describe(&doc.scene)?;
        text.push_str("scene values ((scene): set in the file; (default): not in the file, the format's default applies; \"not set\": an optional key the solver or the application resolves, see the lines above):\n");
        for v in scene_values(&doc)? {
            let value = v.value.as_deref().unwrap_or("not set");
            text.push_str(&format!("  {} = {value} {}\n", v.key, v.source.mark()));
        }
        stdout(&text)
    }
}

/// `granbc optimize` for the application of the scene: the text to print.
struct OptimizeVisit {
    text: String,
    param: String,
    format: Option<Format>,
}

impl AppVisitor for OptimizeVisit {
    type Output = Result<String, CliError>;
    fn visit<A: Application>(self) -> Result<String, CliError> {
        let doc = parse_scene::<A>(&self.text)?;
        let key = crate::scene_io::canonical_key(&doc.table, &self.param);
        let report = A::optimize(&doc.scene, &key)?;
        match self.format {
            Some(Format::Json) => crate::report::to_json(&report),
            Some(Format::Csv) => Ok(report.csv()),
            None => Ok(report.summary()),
        }
    }
}

/// Which help text [`help_text`] is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HelpFor {
    /// `granbc --help`.
    Top,
    /// `granbc run --help`.
    Run,
    /// `granbc sweep --help`.
    Sweep,
    /// `granbc describe --help`.
    Describe,
    /// `granbc range --help`.
    Range,
    /// `granbc branch --help`.
    Branch,
    /// `granbc optimize --help`.
    Optimize,
}

/// The numeric keys of one application's scene ([`sweepable_keys`]).
struct KeysVisit;

impl AppVisitor for KeysVisit {
    type Output = Result<Vec<String>, CliError>;
    fn visit<A: Application>(self) -> Result<Vec<String>, CliError> {
        sweepable_keys::<A>()
    }
}

/// The keys one application's `branch` follows ([`Application::BRANCH_PARAMS`]).
struct BranchKeysVisit;

impl AppVisitor for BranchKeysVisit {
    type Output = Vec<&'static str>;
    fn visit<A: Application>(self) -> Vec<&'static str> {
        A::BRANCH_PARAMS.to_vec()
    }
}

/// The keys one application's `optimize` accepts ([`Application::OPTIMIZE_PARAMS`]).
struct OptimizeKeysVisit;

impl AppVisitor for OptimizeKeysVisit {
    type Output = Vec<&'static str>;
    fn visit<A: Application>(self) -> Vec<&'static str> {
        A::OPTIMIZE_PARAMS.to_vec()
    }
}

/// The heading of the sweepable-keys paragraph of the help texts (tests find the list by it).
pub const SWEEPABLE_KEYS_HEADING: &str = "Sweepable keys";

/// The text after the options of each help: an example, where the example scenes are, and
/// the sweepable keys of every application, generated from its scene format (so the list
/// cannot drift from what `sweep` accepts).
pub fn help_text(which: HelpFor) -> String {
    let examples = match which {
        HelpFor::Top => vec![
            "granbc run examples/fig4_09_three_flows.toml",
            "granbc sweep examples/fig4_16_phase_180.toml --param flow.phi_deg --from 0 --to 10 --steps 21 --zero u_top,m_dot,u_bottom",
            "granbc describe examples/fig4_02_bed_holdup.toml",
            "granbc run examples/ch6/fig6_04_history_delta.toml --format json",
            "granbc run examples/ch7/fig7_33_both_pass.toml",
        ],
        HelpFor::Run => vec![
            "granbc run examples/fig4_09_three_flows.toml",
            "granbc run examples/fig4_09_three_flows.toml --out out/fig4_09 --format json --plot",
            "granbc run examples/ch6/fig6_01_profiles.toml --out out/fig6_01 --plot",
            "granbc run examples/ch6/fig6_04_history_delta.toml --out out/fig6_04",
            "granbc run examples/ch7/fig7_02_segregation_size.toml --out out/fig7_02 --plot",
            "granbc run examples/ch7/fig7_06_sieving_history.toml --format json",
        ],
        HelpFor::Sweep => vec![
            "granbc sweep examples/fig4_16_phase_180.toml --param flow.phi_deg --from 0 --to 10 --steps 21 --zero u_top,m_dot,u_bottom",
            "granbc sweep examples/fig4_16_phase_180.toml --param flow.phi_deg --from 0 --to 10 --steps 41 --out out/fig4_16 --plot --plot-y m_dot,u_top,u_bottom",
            "granbc sweep examples/fig4_03_bed_normal_fraction.toml --param vibration.vn2 --from 0 --to 3 --steps 13 --complement vibration.vt2=3",
            "granbc sweep examples/ch6/fig6_04_history_delta.toml --param mesh.delta --from 1.05 --to 1.15 --steps 3",
            "granbc sweep examples/ch7/fig7_02_segregation_size.toml --param material.r --from 1 --to 1.15 --steps 4",
        ],
        HelpFor::Describe => vec![
            "granbc describe examples/fig4_16_phase_180.toml",
            "granbc describe examples/ch6/fig6_01_profiles.toml",
            "granbc describe examples/ch7/fig7_33_both_pass.toml",
        ],
        HelpFor::Optimize => vec![
            "granbc optimize examples/ch6/fig6_11_optimum_alpha.toml --param vibration.statistical.alpha",
            "    Fig. 6.12: alpha_opt at m_t = 8 (isotropic vibration), with m_dot there and the bracket",
            "granbc optimize examples/ch6/fig6_17_optimum_normal.toml --param vibration.vn2 --format json",
            "    Fig. 6.17: the optimum V_n^2 at alpha = 3, m_t = 8 (V_t^2 = 3 - V_n^2)",
        ],
        HelpFor::Range => vec![
            "granbc range examples/fig4_09_three_flows.toml",
            "    m_t = 6.6: the lower end a fold (flows #2, #3 merge), the upper end where the flow deepens without bound",
            "granbc range examples/range/fig4_06_cold_range.toml --format json",
            "    w_top = 1e-3 (the cold flows of Figs 4.6, 4.7): the fold phi_exist, phi at beta = 2, phi_max",
            "granbc range examples/fig4_06_incline_range_theta.toml",
            "    w_top = 0.3: the flow thins to nothing below, the base deepens without bound above",
        ],
        HelpFor::Branch => vec![
            "granbc branch examples/fig4_08_incline_free_surface.toml --param flow.m_t --out out/fig4_08 --plot",
            "    Fig. 4.8: m_t against w_top at phi = 13.5 deg, its two folds in folds.csv",
            "granbc branch examples/fig4_09_three_flows.toml --param flow.phi_deg --format json",
            "    the flows of hold-up 6.6 against phi, through the folds that end the steady range",
        ],
    };
    let mut s = String::from("Examples:\n");
    for e in examples {
        s.push_str(&format!("  {e}\n"));
    }
    if which == HelpFor::Top {
        s.push_str("  granbc range examples/fig4_09_three_flows.toml\n");
        s.push_str("  granbc branch examples/fig4_08_incline_free_surface.toml --param flow.m_t\n");
        s.push_str(
            "  granbc optimize examples/ch6/fig6_11_optimum_alpha.toml --param vibration.statistical.alpha\n",
        );
    }
    s.push_str(
        "\nExample scenes (one per figure family of Chapter 4, each with the command of its figure in its header comment) are in the folder examples/ of the repository, relative to the checkout; scenes for range and branch also in examples/range/; the sieve scenes of Chapter 6 (Figs 6.1-6.22) in examples/ch6/; the binary-mixture scenes of Chapter 7 (Figs 7.2-7.33) in examples/ch7/.\n",
    );
    if which == HelpFor::Range {
        return s;
    }
    if which == HelpFor::Optimize {
        for name in crate::app::APPLICATIONS {
            if let Ok(keys) = with_application(name, OptimizeKeysVisit)
                && !keys.is_empty()
            {
                s.push_str(&format!(
                    "\nKeys `{name}` scenes can optimize (--param): {}\n",
                    keys.join(", ")
                ));
            }
        }
        return s;
    }
    if which == HelpFor::Branch {
        for name in crate::app::APPLICATIONS {
            if let Ok(keys) = with_application(name, BranchKeysVisit)
                && !keys.is_empty()
            {
                s.push_str(&format!(
                    "\nKeys `{name}` scenes can follow (--param): {}\n",
                    keys.join(", ")
                ));
            }
        }
        return s;
    }
    for name in crate::app::APPLICATIONS {
        s.push_str(&format!(
            "\n{SWEEPABLE_KEYS_HEADING} of `{name}` scenes (--param, --param2; `vibration.KEY` is short for the vibration form the scene uses):\n"
        ));
        match with_application(name, KeysVisit).and_then(|keys| keys) {
            Ok(keys) => s.push_str(&wrap(&keys, 96)),
            Err(e) => s.push_str(&format!("  (the list could not be generated: {e})\n")),
        }
    }
    s
}

/// `items` joined by ", " in lines of at most `width` characters (an item longer than that
/// on its own line), each indented by two spaces.
fn wrap(items: &[String], width: usize) -> String {
    let mut out = String::new();
    let mut line = String::new();
    for (i, item) in items.iter().enumerate() {
        let piece = if i + 1 < items.len() {
            format!("{item},")
        } else {
            item.clone()
        };
        if !line.is_empty() && line.len() + 1 + piece.len() > width {
            out.push_str(&format!("  {line}\n"));
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(&piece);
    }
    if !line.is_empty() {
        out.push_str(&format!("  {line}\n"));
    }
    out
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
            Command::Optimize { format, .. } => *format == Some(Format::Json),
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
            zero,
            zero_tol,
            zero_max_iterations,
            plot,
            plot_y,
        } => {
            let (text, name) = read_scene(&scene)?;
            let zero = (!zero.is_empty()).then(|| {
                let d = ZeroConfig::default();
                ZeroRequest {
                    scalars: zero.iter().map(|z| z.trim().to_string()).collect(),
                    config: ZeroConfig {
                        x_tol: zero_tol.unwrap_or(d.x_tol),
                        max_iterations: zero_max_iterations.unwrap_or(d.max_iterations),
                    },
                }
            });
            let plot = plot.then(|| plot_y.iter().map(|c| c.trim().to_string()).collect());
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
                    zero,
                    plot,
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
        Command::Optimize { scene, param, format } => {
            let (text, name) = read_scene(&scene)?;
            stdout(&with_application(&name, OptimizeVisit { text, param, format })??)
        }
    }
}
