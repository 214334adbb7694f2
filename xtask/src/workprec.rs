//! `cargo xtask workprec [--quick]`: the work-precision tables of the Chapter 4 solves
//! (accuracy of w_top, β, ṁ against a tight reference, and the cost of a solve, a warm-started
//! solve, a full shot and a core residual), written to `docs/performance-workprec.md`.
//!
//! Times are best-of-N wall-clock loops (`std::time::Instant`), N chosen so that each
//! measurement runs for at least [`MIN_TIME`] (fewer with `--quick`); the load average of the
//! machine is recorded at the start and the end of the run, since the machine may be shared.

use anyhow::{Context, Result, bail};
use incline::scene::{MethodName, PresetName};
use incline::{Model, Scene, Solution, SteadyFlows, catalogue};
use std::fmt::Write as _;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

/// Each best-of-N measurement of a full run lasts at least this long (seconds).
const MIN_TIME: f64 = 0.2;
/// The same with `--quick`.
const MIN_TIME_QUICK: f64 = 0.02;
/// Reference tolerances (accurate preset, rtol, atol) and the tighter check of the reference.
const REF_TOL: (f64, f64) = (1e-13, 1e-15);
const CHECK_TOL: (f64, f64) = (1e-14, 1e-16);
/// The RK4 steps tabulated.
const RK4_STEPS: [f64; 3] = [0.05, 0.02, 0.01];
/// The guess of `solve_near` is this factor times the row's own root (a continuation step).
const NEAR_FACTOR: f64 = 1.01;

/// The best-of-N policy.
struct Timer {
    min_time: f64,
    min_n: usize,
    max_n: usize,
}

/// A best-of-N measurement: the best time (s), N, and the last value.
struct Timed<T> {
    best: f64,
    n: usize,
    value: T,
}

impl Timer {
    /// Runs `f` once (warm-up and calibration), then until the loop has lasted `min_time`
    /// (at least `min_n`, at most `max_n` runs in all); the best single run.
    fn best_of<T, E>(&self, mut f: impl FnMut() -> Result<T, E>) -> Result<Timed<T>, E> {
        let t0 = Instant::now();
        let mut value = black_box(f()?);
        let t1 = t0.elapsed().as_secs_f64();
        let n = ((self.min_time / t1.max(1e-9)).ceil() as usize).clamp(self.min_n, self.max_n);
        let mut best = t1;
        for _ in 1..n {
            let t = Instant::now();
            let v = black_box(f()?);
            best = best.min(t.elapsed().as_secs_f64());
            // Dropped outside the timed region.
            value = v;
        }
        Ok(Timed { best, n, value })
    }
}

/// One scene of the tables.
struct SceneDef {
    title: &'static str,
    scene: Scene,
    /// Index (0-based, in order of w_top) of the reference solution reported.
    report: usize,
    /// Number of steady flows expected (the reference must find exactly these).
    expected: usize,
    /// Tabulate the cost breakdown of a solve for this scene.
    breakdown: bool,
}

fn scenes() -> Vec<SceneDef> {
    vec![
        SceneDef {
            title: "Horizontal bed (Fig. 4.2: α = 2, V_t² = 0, V_n² = 3, V_τ² = 0, θ = π/6, e = e_w = 0.9, φ = 0, m_t = 5)",
            scene: catalogue::fig4_2_bed(catalogue::BED_M_T),
            report: 0,
            expected: 1,
            breakdown: false,
        },
        SceneDef {
            title: "α = 0 incline (θ = π/6, e = e_w = 0.9, φ = 13.5°, m_t = 6.6), solution #2 of three",
            scene: catalogue::fig4_9_three_flows(),
            report: 1,
            expected: 3,
            breakdown: false,
        },
        SceneDef {
            title: "Vibrating incline (α = 1, V_t² = V_n² = 1.5, V_τ² = 0, b₁₂ = 0.75, θ = π/6, e = e_w = 0.9, φ = 13.5°, m_t = 6.6)",
            scene: catalogue::anisotropic_incline(),
            report: 0,
            expected: 1,
            breakdown: true,
        },
    ]
}

/// The settings of one row.
#[derive(Clone, Copy)]
enum Kind {
    Reference,
    Check,
    Preset(PresetName),
    Rk4(f64),
}

impl Kind {
    fn label(self) -> String {
        match self {
            Kind::Reference => "reference".into(),
            Kind::Check => "check".into(),
            Kind::Preset(PresetName::Fast) => "fast".into(),
            Kind::Preset(PresetName::Default) => "default".into(),
            Kind::Preset(PresetName::Accurate) => "accurate".into(),
            Kind::Rk4(h) => format!("RK4 h = {h}"),
        }
    }

    /// The scene with this row's solver settings; RK4 scans only `range`.
    fn apply(self, base: &Scene, range: (f64, f64)) -> Scene {
        let mut s = base.clone();
        match self {
            Kind::Reference | Kind::Check => {
                let (rtol, atol) = if matches!(self, Kind::Reference) {
                    REF_TOL
                } else {
                    CHECK_TOL
                };
                s.solver.preset = PresetName::Accurate;
                s.solver.ode.rtol = Some(rtol);
                s.solver.ode.atol = Some(atol);
            }
            Kind::Preset(p) => s.solver.preset = p,
            Kind::Rk4(h) => {
                s.solver.preset = PresetName::Default;
                s.solver.ode.method = Some(MethodName::Rk4);
                s.solver.ode.step = Some(h);
                s.solver.scan.w_top_min = range.0;
                s.solver.scan.w_top_max = range.1;
            }
        }
        s
    }
}

/// What one row measured.
struct Row {
    label: String,
    /// The ODE method line of `Model::describe`.
    ode: String,
    model: Model,
    flows: SteadyFlows,
    /// Index of the solution matched to the reference (nearest w_top).
    matched: usize,
    steps: usize,
    rhs: usize,
    solve: Timed<()>,
    near: Option<Timed<f64>>,
    shot: Timed<f64>,
    core: Timed<f64>,
}

impl Row {
    fn sol(&self) -> &Solution {
        &self.flows.solutions[self.matched]
    }
}

fn nearest(flows: &SteadyFlows, w: f64) -> usize {
    flows
        .solutions
        .iter()
        .enumerate()
        .min_by(|a, b| {
            (a.1.scalars.w_top - w)
                .abs()
                .total_cmp(&(b.1.scalars.w_top - w).abs())
        })
        .map_or(0, |(i, _)| i)
}

/// The "solver:" line of `Model::describe`, without the preset and the step budget.
fn ode_line(model: &Model) -> String {
    let d = model.describe();
    let line = d.lines().find(|l| l.starts_with("solver:")).unwrap_or("");
    let line = line.split_once("; ").map_or(line, |(_, m)| m);
    let line = line.split(", max_steps").next().unwrap_or(line);
    line.replace("Dormand-Prince 5(4), ", "DP ")
}

/// Which solution of a row is reported.
#[derive(Clone, Copy)]
enum Pick {
    /// The one with this index (the reference).
    Index(usize),
    /// The one nearest to this w_top (every other row).
    Nearest(f64),
}

fn measure(kind: Kind, base: &Scene, range: (f64, f64), pick: Pick, timer: &Timer) -> Result<Row> {
    let scene = kind.apply(base, range);
    let m_t = scene.flow.m_t.context("hold-up scene")?;
    let model = Model::new(&scene)?;
    let mut flows = None;
    let solve = timer.best_of(|| {
        flows = Some(model.solve()?);
        Ok::<(), incline::InclineError>(())
    })?;
    let flows = flows.context("solve ran")?;
    let matched = match pick {
        Pick::Index(i) => i.min(flows.solutions.len().saturating_sub(1)),
        Pick::Nearest(w) => nearest(&flows, w),
    };
    let w = flows.solutions[matched].scalars.w_top;
    let (shot_at_root, _) = model.residual_for_holdup(w, m_t)?;
    let info = shot_at_root.trajectory.info;
    // A failed warm start is reported, not fatal.
    let near = timer
        .best_of(|| model.solve_near(NEAR_FACTOR * w).map(|s| s.scalars.w_top))
        .ok();
    let shot = timer.best_of(|| model.residual_for_holdup(w, m_t).map(|r| r.1.residual))?;
    let core = timer.best_of(|| model.holdup_residual(w, m_t))?;
    Ok(Row {
        label: kind.label(),
        ode: ode_line(&model),
        model,
        flows,
        matched,
        steps: info.steps,
        rhs: info.rhs_evaluations,
        solve,
        near,
        shot,
        core,
    })
}

/// A time in seconds, in ms with three significant digits.
fn ms(t: f64) -> String {
    let v = t * 1e3;
    if v >= 100.0 {
        format!("{v:.0} ms")
    } else if v >= 10.0 {
        format!("{v:.1} ms")
    } else if v >= 1.0 {
        format!("{v:.2} ms")
    } else {
        format!("{v:.3} ms")
    }
}

fn rel_err(x: f64, reference: f64) -> String {
    if reference == 0.0 {
        if x == 0.0 {
            "0 (exact)".into()
        } else {
            format!("{:.1e} (abs.)", x.abs())
        }
    } else {
        let e = ((x - reference) / reference).abs();
        if e == 0.0 { "0".into() } else { format!("{e:.1e}") }
    }
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unavailable".into())
}

fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into())
}

/// UTC date and time from the system clock (civil-from-days, proleptic Gregorian).
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02} UTC",
        rem / 3600,
        (rem % 3600) / 60
    )
}

/// The table of one scene.
fn table(out: &mut String, rows: &[Result<Row, (String, String)>], reference: &Solution) {
    let r = &reference.scalars;
    let _ = writeln!(
        out,
        "Reference (accurate preset, rtol = {:e}, atol = {:e}): w_top = {:.15}, β = {:.15}, ṁ = {:.15}.\n",
        REF_TOL.0, REF_TOL.1, r.w_top, r.beta, r.m_dot
    );
    out.push_str(
        "| settings | ODE | solutions | steps / RHS | err w_top | err β | err ṁ | root (evals) | solve | solve_near | shot | core residual | N (solve/near/shot/core) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for row in rows {
        match row {
            Err((label, e)) => {
                let _ = writeln!(
                    out,
                    "| {label} | failed: {} | | | | | | | | | | | |",
                    e.replace('|', "/")
                );
            }
            Ok(row) => {
                let s = &row.sol().scalars;
                let n = row.flows.solutions.len();
                let rejected = row.flows.rejected.len();
                let sols = if rejected > 0 {
                    format!("{n} (+{rejected} rejected)")
                } else {
                    n.to_string()
                };
                let near = row.near.as_ref().map_or("failed".to_string(), |t| {
                    let same = ((t.value - s.w_top) / s.w_top).abs();
                    if same > 1e-6 {
                        format!("{} (other root, w_top = {:.6})", ms(t.best), t.value)
                    } else {
                        ms(t.best)
                    }
                });
                let _ = writeln!(
                    out,
                    "| {} | {} | {sols} | {} / {} | {} | {} | {} | {} ({}) | {} | {near} | {} | {} | {}/{}/{}/{} |",
                    row.label,
                    row.ode,
                    row.steps,
                    row.rhs,
                    if row.label == "reference" {
                        "—".into()
                    } else {
                        rel_err(s.w_top, r.w_top)
                    },
                    if row.label == "reference" {
                        "—".into()
                    } else {
                        rel_err(s.beta, r.beta)
                    },
                    if row.label == "reference" {
                        "—".into()
                    } else {
                        rel_err(s.m_dot, r.m_dot)
                    },
                    row.sol().root.method,
                    row.sol().root.iterations,
                    ms(row.solve.best),
                    ms(row.shot.best),
                    ms(row.core.best),
                    row.solve.n,
                    row.near.as_ref().map_or(0, |t| t.n),
                    row.shot.n,
                    row.core.n,
                );
            }
        }
    }
    out.push('\n');
}

/// The cost breakdown of a solve (scene 3): the scan shots at the scan tolerance, summed over
/// the scan's own samples; the root refinement (its accepted candidate is the full shot).
fn breakdown(
    out: &mut String,
    rows: &[Result<Row, (String, String)>],
    parallel: &[f64],
    timer: &Timer,
) -> Result<()> {
    out.push_str(
        "| preset | solve, 1 thread | solve, default threads (table above) | scan samples (evaluable) | Σ scan shots (core, scan tol.) | root evaluations | rest: refinement + checks (by difference) | core residual at root: scan tol. / preset tol. | full shot at root | solve / core residual at root (preset tol.) |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (k, row) in rows.iter().flatten().enumerate() {
        let scene = row.model.scene().clone();
        if scene.solver.ode.method.is_some() || scene.solver.ode.rtol.is_some() {
            continue;
        }
        let m_t = scene.flow.m_t.context("hold-up scene")?;
        // The scan's settings (ODE tolerances and ξ-rule), as `Model::solve` evaluates them.
        let scan_model = &row.model;
        let samples: Vec<f64> = row.flows.scan.iter().map(|(w, _)| *w).collect();
        let evaluable = row.flows.scan.iter().filter(|(_, r)| r.is_some()).count();
        // Per-sample best over repeated sweeps.
        let mut best = vec![f64::INFINITY; samples.len()];
        let sweep = timer.best_of(|| {
            for (w, b) in samples.iter().zip(best.iter_mut()) {
                let t = Instant::now();
                let _ = black_box(scan_model.scan_residual(*w, m_t));
                *b = b.min(t.elapsed().as_secs_f64());
            }
            Ok::<(), anyhow::Error>(())
        })?;
        let scan_sum: f64 = best.iter().sum();
        let w_root = row.sol().scalars.w_top;
        let core_scan = timer.best_of(|| scan_model.scan_residual(w_root, m_t))?;
        let evaluations: usize = row.flows.solutions.iter().map(|s| s.root.iterations).sum();
        let rest = row.solve.best - scan_sum;
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} ({evaluable}) | {} ({:.0} %; {} sweeps) | {evaluations} | {} ({:.0} %) | {} / {} | {} | {:.0} |",
            row.label,
            ms(row.solve.best),
            parallel.get(k).map_or("—".to_string(), |t| ms(*t)),
            samples.len(),
            ms(scan_sum),
            100.0 * scan_sum / row.solve.best,
            sweep.n,
            ms(rest),
            100.0 * rest / row.solve.best,
            ms(core_scan.best),
            ms(row.core.best),
            ms(row.shot.best),
            row.solve.best / row.core.best,
        );
    }
    out.push('\n');
    Ok(())
}

/// The hidden argument that runs [`breakdown_child`].
const BREAKDOWN_CHILD: &str = "--breakdown-child";
/// Marks the child's table on its standard output.
const BREAKDOWN_MARK: &str = "<!-- breakdown -->";

/// Re-runs this executable with `RAYON_NUM_THREADS=1` for the breakdown table of the scene
/// marked `breakdown`; `parallel` holds the preset rows' solve times at the default threads.
fn spawn_breakdown(parallel: &[String], quick: bool) -> Result<String> {
    let exe = std::env::current_exe().context("path of the xtask executable")?;
    let mut cmd = std::process::Command::new(exe);
    cmd.arg("workprec").arg(BREAKDOWN_CHILD).args(parallel);
    if quick {
        cmd.arg("--quick");
    }
    let out = cmd
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .context("running the breakdown child")?;
    if !out.status.success() {
        bail!("breakdown child failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let text = String::from_utf8(out.stdout)?;
    match text.split(BREAKDOWN_MARK).nth(1) {
        Some(t) => Ok(t.trim_start().to_string()),
        None => bail!("breakdown child printed no table"),
    }
}

/// The breakdown table (one thread), printed between [`BREAKDOWN_MARK`]s.
fn breakdown_child(parallel: &[f64], timer: &Timer) -> Result<()> {
    let def = scenes()
        .into_iter()
        .find(|d| d.breakdown)
        .context("a scene marked for the breakdown")?;
    let full_range = (def.scene.solver.scan.w_top_min, def.scene.solver.scan.w_top_max);
    let mut rows = Vec::new();
    for p in [PresetName::Fast, PresetName::Default, PresetName::Accurate] {
        let kind = Kind::Preset(p);
        rows.push(
            measure(kind, &def.scene, full_range, Pick::Index(def.report), timer)
                .map_err(|e| (kind.label(), format!("{e:#}"))),
        );
    }
    let mut out = String::new();
    breakdown(&mut out, &rows, parallel, timer)?;
    println!("{BREAKDOWN_MARK}\n{out}{BREAKDOWN_MARK}");
    Ok(())
}

/// Runs every scene and writes `docs/performance-workprec.md`.
pub fn run(root: &Path, args: &[String]) -> Result<()> {
    let quick = args.iter().any(|a| a == "--quick");
    // Internal: the cost breakdown, run in a child process with one rayon thread (the scan's
    // shots are evaluated in parallel; a sequential solve is what the breakdown adds up).
    let child = args.iter().position(|a| a == BREAKDOWN_CHILD);
    if child.is_none()
        && let Some(a) = args.iter().find(|a| *a != "--quick")
    {
        bail!("workprec: unknown argument `{a}` (usage: cargo xtask workprec [--quick])");
    }
    let timer = if quick {
        Timer {
            min_time: MIN_TIME_QUICK,
            min_n: 1,
            max_n: 1000,
        }
    } else {
        Timer {
            min_time: MIN_TIME,
            min_n: 3,
            max_n: 100_000,
        }
    };
    if let Some(i) = child {
        let parallel = args[i + 1..]
            .iter()
            .filter(|a| *a != "--quick")
            .map(|a| a.parse::<f64>())
            .collect::<Result<Vec<_>, _>>()
            .context("breakdown child: solve times")?;
        return breakdown_child(&parallel, &timer);
    }
    let t_run = Instant::now();
    let load_start = load_average();
    let started = utc_now();
    let nproc = std::thread::available_parallelism().map_or(0, usize::from);
    let threads = std::env::var("RAYON_NUM_THREADS").unwrap_or_else(|_| "unset: one per core".into());
    let mut body = String::new();
    let mut breakdown_text = String::new();
    for def in scenes() {
        println!("{}", def.title);
        let t_scene = Instant::now();
        let full_range = (def.scene.solver.scan.w_top_min, def.scene.solver.scan.w_top_max);
        let reference = measure(
            Kind::Reference,
            &def.scene,
            full_range,
            Pick::Index(def.report),
            &timer,
        )
        .with_context(|| format!("reference of {}", def.title))?;
        if reference.flows.solutions.len() != def.expected {
            bail!(
                "{}: the reference finds {} steady flows, {} expected",
                def.title,
                reference.flows.solutions.len(),
                def.expected
            );
        }
        let ref_sol = reference.flows.solutions[def.report].clone();
        let w_ref = ref_sol.scalars.w_top;
        let ws: Vec<f64> = reference
            .flows
            .solutions
            .iter()
            .map(|s| s.scalars.w_top)
            .collect();
        let w_lo = ws.iter().copied().fold(f64::INFINITY, f64::min);
        let w_hi = ws.iter().copied().fold(0.0, f64::max);
        let rk4_range = (0.5 * w_lo, 2.0 * w_hi);
        let mut rows: Vec<Result<Row, (String, String)>> = Vec::new();
        rows.push(Ok(reference));
        let kinds = [
            Kind::Check,
            Kind::Preset(PresetName::Fast),
            Kind::Preset(PresetName::Default),
            Kind::Preset(PresetName::Accurate),
        ]
        .into_iter()
        .chain(RK4_STEPS.iter().map(|&h| Kind::Rk4(h)));
        for kind in kinds {
            let t = Instant::now();
            let row = measure(kind, &def.scene, rk4_range, Pick::Nearest(w_ref), &timer)
                .map_err(|e| (kind.label(), format!("{e:#}")));
            println!("  {:<14} {:>7.1} s", kind.label(), t.elapsed().as_secs_f64());
            rows.push(row);
        }
        let _ = writeln!(body, "## {}\n", def.title);
        table(&mut body, &rows, &ref_sol);
        let _ = writeln!(
            body,
            "RK4 rows scan only w_top ∈ [{:.4}, {:.4}] = [0.5·min, 2·max] of the reference roots (the default \
             range [{:e}, {}] makes a full RK4 solve take minutes: hot columns integrate at the fixed step to \
             the depth limit); their solve times are for that narrowed range. Scene time {:.1} s.\n",
            rk4_range.0,
            rk4_range.1,
            full_range.0,
            full_range.1,
            t_scene.elapsed().as_secs_f64()
        );
        if def.breakdown {
            let parallel: Vec<String> = rows
                .iter()
                .flatten()
                .filter(|r| {
                    r.model.scene().solver.ode.method.is_none() && r.model.scene().solver.ode.rtol.is_none()
                })
                .map(|r| r.solve.best.to_string())
                .collect();
            breakdown_text = spawn_breakdown(&parallel, quick)?;
        }
    }
    let load_end = load_average();
    let run_time = t_run.elapsed().as_secs_f64();
    let mut out = String::new();
    let _ = write!(
        out,
        "<!-- Generated file: do not edit. Regenerate with `cargo xtask workprec` (or `cargo xtask workprec --quick` \
         for a fast, less careful run); the generator is xtask/src/workprec.rs. -->\n\n\
         # Work-precision of the Chapter 4 solves (generated)\n\n\
         Generated by `cargo xtask workprec{}` on {started}, run time {run_time:.0} s.\n\n\
         * Machine: `nproc` = {nproc}, {}; release profile; the scan of a solve runs on rayon's threads \
         (`RAYON_NUM_THREADS` = {threads}).\n\
         * Load average (1, 5, 15 min, `/proc/loadavg`): **{load_start}** at the start, **{load_end}** at the end \
         (above ~0.5 other work shares the cores and inflates the absolute times; ratios between rows are more robust).\n\
         * Times: best of N single runs (`std::time::Instant`), N chosen so that each measurement lasts ≥ {} s{} \
         (N in the last column). *solve* = `Model::solve` (scan + root refinement + full shots + checks); \
         *solve_near* = `Model::solve_near` from a guess {} % above the row's root; *shot* = one full integration at \
         the root with the base conditions (`Model::residual_for_holdup`); *core residual* = the 4-component \
         residual at the root (`Model::holdup_residual`, what the scan and the root finder evaluate).\n\
         * Errors: relative, of the solution matched to the reference flow by nearest w_top (ṁ ≡ 0 exactly on the \
         horizontal bed). Row *check*: accurate preset at rtol = {:e}, atol = {:e}; its difference from the \
         reference estimates the reference's own error. *steps / RHS*: accepted steps and right-hand-side \
         evaluations of the full shot at the root. *root (evals)*: `root.method` and `root.iterations` (residual \
         evaluations of the refinement, all stages). RK4 rows use the default preset's root tolerance and ξ-rule.\n\n",
        if quick { " --quick" } else { "" },
        cpu_model(),
        timer.min_time,
        if quick {
            ", at least 1 run"
        } else {
            ", at least 3 runs"
        },
        ((NEAR_FACTOR - 1.0) * 100.0).round(),
        CHECK_TOL.0,
        CHECK_TOL.1,
    );
    out.push_str(&body);
    out.push_str(
        "## Cost of a solve (vibrating incline, scene 3)\n\n\
         The scan evaluates the core residual at the scan tolerance (rtol = atol = max(preset rtol, \
         `solver.scan.rtol` = 1e-4), i.e. the same for every preset, and the default ξ-rule where the preset's is the adaptive one of `accurate`: `Model::scan_residual`) on its samples (`flows.scan`); Σ scan shots \
         re-evaluates exactly those samples with those settings (per-sample best over repeated sweeps). Root \
         evaluations are `root.iterations` summed over the solutions: the paired secant rounds (two shots each) at \
         scan tolerance, the predictor pair at √(scan rtol·rtol), and the rounds at the preset's tolerances, whose \
         candidate is the full shot (the accepted one is the solution); the rest (that refinement, energy-balance \
         check, assembly) is the difference. The solve evaluates each scan pass in parallel (rayon), so this table is \
         measured in a child process with `RAYON_NUM_THREADS=1` (sequential solve: the parts add up); the \
         default-threads column repeats the solve times of the table above (machine threads, load permitting).\n\n",
    );
    out.push_str(&breakdown_text);
    let path = root.join("docs").join("performance-workprec.md");
    std::fs::create_dir_all(root.join("docs"))?;
    std::fs::write(&path, out)?;
    println!(
        "wrote {} in {run_time:.1} s (load {load_start} -> {load_end})",
        path.display()
    );
    Ok(())
}
