//! `sweep --plot`: SVG plots of scalars against the first parameter, one line per flow label
//! and second-parameter value.

use crate::toy::{Toy, toy_text};
use granbc_cli::report::Format;
use granbc_cli::scene_io::parse_scene;
use granbc_cli::sweep::{Axis, SweepSpec, run_sweep};

fn axis(key: &str, from: f64, to: f64, steps: usize) -> Axis {
    Axis {
        key: key.into(),
        from,
        to,
        steps,
        log: false,
    }
}

#[test]
fn one_line_per_label_and_second_parameter_value() {
    let doc = parse_scene::<Toy>(toy_text()).unwrap();
    let sp = SweepSpec {
        axes: vec![axis("p.x", 0.0, 3.6, 10), axis("p.y", 0.0, 0.1, 2)],
        complement: None,
        same: Vec::new(),
    };
    let table = run_sweep(&doc, &sp, false).unwrap();
    // k = 7 at every flow says nothing as a line: only s is plotted by default.
    assert_eq!(table.default_plot_columns(), ["s"]);
    let plots = table.plots(&["s".into(), "k".into()]).unwrap();
    let names: Vec<&str> = plots.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["plot_s.svg", "plot_k.svg"]);
    let svg = &plots[0].1;
    // Labels #1, #2 at y = 0 and at y = 0.1 (two flows on [2, 2.4)).
    assert_eq!(svg.matches("<polyline").count(), 4, "{svg}");
    for legend in ["#1, y = 0", "#2, y = 0", "#1, y = 0.1", "#2, y = 0.1"] {
        assert!(svg.contains(legend), "{legend} missing");
    }
    assert!(svg.contains("s against p.x"));
    let e = table.plots(&["nope".into()]).unwrap_err();
    assert!(
        e.to_string()
            .contains("--plot-y `nope` is not a scalar column; one of s, k"),
        "{e}"
    );

    // Written with the table, and a later sweep without plots removes them.
    let dir = crate::scratch("plots");
    let cols = vec!["s".to_string()];
    let written = table.write_with(&dir, Format::Csv, Some(&cols)).unwrap();
    assert_eq!(written.len(), 2);
    assert!(dir.join("plot_s.svg").is_file() && dir.join("sweep.csv").is_file());
    table.write(&dir, Format::Csv).unwrap();
    assert!(!dir.join("plot_s.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The grid's shape comes from the axes, not from the values: a first axis with equal values
/// (`--from 0.5 --to 0.5 --steps 3`) still gives one line per second-parameter value.
#[test]
fn a_first_axis_with_repeated_values_keeps_the_grid_shape() {
    let doc = parse_scene::<Toy>(toy_text()).unwrap();
    let sp = SweepSpec {
        axes: vec![axis("p.x", 0.5, 0.5, 3), axis("p.y", 0.0, 0.1, 2)],
        complement: None,
        same: Vec::new(),
    };
    let table = run_sweep(&doc, &sp, false).unwrap();
    assert_eq!(table.shape, (3, 2));
    let plots = table.plots(&["s".into()]).unwrap();
    assert_eq!(plots[0].1.matches("<polyline").count(), 2);
    assert!(plots[0].1.contains("#1, y = 0.1"));
}
