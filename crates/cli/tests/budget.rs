//! Issue 9, case 4: `solver.method = "rk4"` with `step = 1e-6` and `max_steps = 1e8` ran for
//! minutes with no sign of life (step 1e-6 is now refused: the smallest accepted step is 1e-4,
//! which still runs for minutes on the full w_top range). With a wall-clock budget of 2.5 s, `granbc run` prints a
//! progress line on stderr once the run has taken 2 s and ends with exit 3 and the typed
//! budget error naming `solver.budget.seconds`; with an evaluation budget it ends the same way
//! naming `solver.budget.evaluations`.

use std::path::PathBuf;
use std::process::Command;

fn scene_with(name: &str, extra: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("granbc-cli-budget-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/fig4_02_bed_holdup.toml");
    let text = std::fs::read_to_string(base).unwrap();
    let path = dir.join("scene.toml");
    std::fs::write(
        &path,
        format!("{text}\n[solver.ode]\nmethod = \"rk4\"\nstep = 1e-4\nmax_steps = 100000000\n{extra}"),
    )
    .unwrap();
    path
}

fn run(path: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_granbc"))
        .args(["run", path.to_str().unwrap()])
        .output()
        .expect("the granbc binary runs")
}

#[test]
fn a_long_rk4_run_shows_progress_and_ends_at_its_wall_clock_budget() {
    let out = run(&scene_with("seconds", "[solver.budget]\nseconds = 2.5\n"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.contains("solver.budget.seconds") && err.contains("budget exhausted"),
        "{err}"
    );
    // The run lasts at least its 2.5 s budget, so the 2 s progress line is printed.
    assert!(err.contains("still solving"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn an_evaluation_budget_ends_the_run_with_its_key() {
    let out = run(&scene_with(
        "evaluations",
        "[solver.budget]\nevaluations = 100000\n",
    ));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(err.contains("solver.budget.evaluations"), "{err}");
}
