//! The `granbc` command: granular flows at vibrating surfaces from TOML scene files.
//!
//! This crate owns every file format of granbc (the applications own scenes and models):
//! TOML scenes in ([`scene_io`]), CSV, JSON and SVG out ([`report`], [`sweep`]). `run`,
//! `sweep` and `describe` are written once against the [`app::Application`] trait; a scene
//! file names its application in the top-level key `application` (absent: `incline`), and
//! each application implements the trait in its own module ([`incline`]: Chapter 4;
//! [`sieve`]: Chapter 6, monosized beds draining through vibrating sieves; [`sieve_binary`]:
//! Chapter 7, binary mixtures segregating and draining through vibrating sieves). The binary
//! `granbc` has six subcommands:
//!
//! - `granbc run SCENE.toml [--out DIR] [--format csv|json] [--plot]` — every steady flow of
//!   the scene, its scalars (β, ṁ (4.24), slip, u_top, u_bottom, ū, ν̄, w̄, w_top, w_base)
//!   and profiles ν(Y), w(Y), u(Y);
//! - `granbc sweep SCENE.toml --param KEY --from A --to B --steps N [--param2 …]
//!   [--zero SCALAR,…] [--plot [--plot-y SCALAR,…]]` — the scalars over a grid of one or two
//!   dotted scene keys, in parallel (rayon), identical to a serial run; zero crossings of
//!   chosen scalars between grid points refined by Brent on the parameter, per flow label;
//!   plots of scalars against the parameter;
//! - `granbc describe SCENE.toml` — the model terms the scene activates, the units, every
//!   scene value marked `(scene)` or `(default)`, and the solver settings;
//! - `granbc range SCENE.toml [--format csv|json]` — the steady range in φ at the scene's
//!   hold-up (or its fixed w_top), both ends by continuation with the criterion of each
//!   ([`range`]; optional for an application: [`app::Application::range`]);
//! - `granbc branch SCENE.toml --param KEY [--out DIR] [--format csv|json] [--plot]` — the
//!   solution family followed through its folds ([`branch`]; [`app::Application::branch`]);
//! - `granbc optimize SCENE.toml --param KEY [--format csv|json]` — the value of a parameter
//!   that maximizes the application's objective (the sieve: α_opt or the optimum V_n² for the
//!   flow rate ṁ₁; [`app::Application::optimize`]).
//!
//! A bad scene names the key and its allowed range ([`CliError`]); no input makes it panic.
//!
//! ```
//! use granbc_cli::app::Application;
//! use granbc_cli::incline::Incline;
//! use granbc_cli::scene_io::parse_scene;
//!
//! // Fig. 4.2: a horizontal bed (φ = 0) vibrated normally, α = 2, V_n² = 3, θ = π/6.
//! let doc = parse_scene::<Incline>(r#"
//!     application = "incline"
//!     [material]
//!     e = 0.9
//!     e_w = 0.9
//!     [base]
//!     theta = 0.5235987755982988
//!     [vibration.statistical]
//!     alpha = 2.0
//!     vt2 = 0.0
//!     vn2 = 3.0
//!     vtau2 = 0.0
//!     [flow]
//!     m_t = 5.0
//!     [solver]
//!     preset = "fast"
//! "#)?;
//! let report = Incline::run(&doc.scene)?;
//! assert_eq!(report.solutions.len(), 1);
//! let json: serde_json::Value = serde_json::from_str(&report.json()?).unwrap();
//! assert_eq!(json["solutions"][0]["profiles"]["Y"].as_array().unwrap().len(), 101);
//!
//! // An unknown key is refused and named with its full path.
//! let err = parse_scene::<Incline>("[material]\ne = 0.9\ne_w = 0.9\nnu_max = 0.6\n").unwrap_err();
//! assert_eq!(err.key(), Some("material.nu_max"));
//!
//! // Solver settings are grouped: the flat keys of the old layout are unknown keys.
//! let old = parse_scene::<Incline>("[solver]\nscan_points = 20\n").unwrap_err();
//! assert_eq!(old.key(), Some("solver.scan_points"));
//! let text = "[material]\ne = 0.9\ne_w = 0.9\n[base]\ntheta = 0.5\n[flow]\nm_t = 5.0\n\
//!             [solver.scan]\npoints = 20\n[solver.ode]\nrtol = 1e-7\n";
//! assert_eq!(parse_scene::<Incline>(text)?.scene.solver.scan.points, Some(20));
//! # Ok::<(), granbc_cli::CliError>(())
//! ```

pub mod app;
pub mod branch;
pub mod cli;
mod error;
pub mod incline;
pub mod range;
pub mod report;
pub mod scene_io;
pub mod sieve;
pub mod sieve_binary;
pub mod sweep;

pub use error::CliError;
