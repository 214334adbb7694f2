use sieve_mono::{Model, Scene};
#[test]
fn probe() {
    let s: Scene = toml::from_str("[material]\ne = 0.9\ne_w = 0.9\n[mesh]\ndelta = 1.1\n[vibration.statistical]\nalpha = 1.0\n[flow]\nm_t = 4.0\n").unwrap();
    let m = Model::new(&s).unwrap();
    let q = m.unique_state().unwrap();
    let n = 50;
    let t = std::time::Instant::now();
    for _ in 0..n { std::hint::black_box(m.solve().unwrap()); }
    eprintln!("cold solve {:.3} ms", t.elapsed().as_secs_f64() * 1e3 / n as f64);
    let m2 = m.with_holdup(4.04).unwrap();
    let t = std::time::Instant::now();
    for _ in 0..n { std::hint::black_box(m2.solve_near(q.w_top).unwrap()); }
    eprintln!("warm solve {:.3} ms", t.elapsed().as_secs_f64() * 1e3 / n as f64);
    let t = std::time::Instant::now();
    for _ in 0..n { std::hint::black_box(m.residual(q.w_top, &m.solver_record().ode).unwrap()); }
    eprintln!("one full residual {:.3} ms", t.elapsed().as_secs_f64() * 1e3 / n as f64);
    let t = std::time::Instant::now();
    for _ in 0..n { std::hint::black_box(m.residual(q.w_top, &m.solver_record().scan_ode).unwrap()); }
    eprintln!("one scan residual {:.3} ms", t.elapsed().as_secs_f64() * 1e3 / n as f64);
    for ode in [m.solver_record().ode, m.solver_record().scan_ode] {
        let shot = m.shoot(q.w_top, &ode, true).unwrap();
        let info = &shot.trajectory.info;
        eprintln!("steps {:?} depth {:?}", info, shot.trajectory.xs.last());
        let xs = &shot.trajectory.xs;
        let n = xs.len();
        eprintln!("first steps {:?} last {:?}", &xs[..n.min(8)], &xs[n.saturating_sub(4)..]);
    }
    let r = m.solve().unwrap();
    eprintln!("root {:?}", r.states[0].root);
}
