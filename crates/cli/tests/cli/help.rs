//! The help texts: each shows an example, where `examples/` is, and the sweepable keys,
//! generated from the scene schema; every listed key is accepted by `sweep`.

use crate::example;
use clap::CommandFactory;
use granbc_cli::CliError;
use granbc_cli::cli::{Cli, SWEEPABLE_KEYS_HEADING};
use granbc_cli::incline::Incline;
use granbc_cli::scene_io::{SceneDoc, lookup, parse_scene, schema, sweepable_keys};
use granbc_cli::sweep::{Axis, SweepSpec, run_sweep};

fn help_of(sub: Option<&str>) -> String {
    let mut cmd = Cli::command();
    match sub {
        None => cmd.render_help().to_string(),
        Some(name) => cmd.find_subcommand_mut(name).unwrap().render_help().to_string(),
    }
}

/// The keys listed after the heading, up to the next blank line.
fn listed_keys(help: &str) -> Vec<String> {
    let start = help
        .find(&format!("{SWEEPABLE_KEYS_HEADING} of `incline`"))
        .unwrap_or_else(|| panic!("no key list in\n{help}"));
    help[start..]
        .lines()
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .flat_map(|l| l.split(','))
        .map(|k| k.trim().to_string())
        .filter(|k| !k.is_empty())
        .collect()
}

#[test]
fn every_help_shows_an_example_the_examples_folder_and_the_keys() {
    for sub in [None, Some("run"), Some("sweep"), Some("describe")] {
        let help = help_of(sub);
        assert!(help.contains("Examples:"), "{sub:?}: {help}");
        assert!(help.contains("examples/ of the repository"), "{sub:?}");
        let cmd = sub.unwrap_or("run");
        // Every example names a command of its help and an existing example scene.
        let examples: Vec<&str> = help
            .lines()
            .skip_while(|l| *l != "Examples:")
            .skip(1)
            .take_while(|l| l.starts_with("  granbc "))
            .collect();
        assert!(!examples.is_empty(), "{sub:?}");
        assert!(
            examples.iter().any(|e| e.contains(&format!("granbc {cmd} "))),
            "{sub:?}"
        );
        for e in examples {
            let file = e.split_whitespace().find(|w| w.starts_with("examples/")).unwrap();
            let stem = file.trim_start_matches("examples/").trim_end_matches(".toml");
            assert!(example(stem).is_file(), "{e}: no {file}");
        }
        assert_eq!(
            listed_keys(&help),
            sweepable_keys::<Incline>().unwrap(),
            "{sub:?}"
        );
    }
}

#[test]
fn the_listed_keys_are_the_numeric_keys_of_the_scene_schema() {
    let keys = schema::<incline::Scene>().unwrap();
    let names: Vec<&str> = keys.iter().map(|k| k.key.as_str()).collect();
    // Both vibration forms are traced, and non-numeric keys are in the schema but not swept.
    for k in [
        "material.e",
        "flow.phi_deg",
        "vibration.statistical.alpha",
        "vibration.harmonic.t.amplitude",
        "solver.preset",
        "solver.scan.log",
    ] {
        assert!(names.contains(&k), "{k} missing from {names:?}");
    }
    let swept = sweepable_keys::<Incline>().unwrap();
    assert!(
        !swept
            .iter()
            .any(|k| k == "solver.preset" || k == "solver.scan.log")
    );
    assert!(swept.iter().any(|k| k == "solver.scan.points"));
    assert!(keys.iter().find(|k| k.key == "flow.m_t").unwrap().optional);
    assert!(!keys.iter().find(|k| k.key == "material.e").unwrap().optional);
}

fn scene_text(edit: impl Fn(&str) -> String) -> String {
    edit(&std::fs::read_to_string(example("fig4_16_phase_180")).unwrap())
}

/// The scenes in which the keys are tried: a key is accepted if a one-point sweep of it runs
/// in one of them (its vibration form and base form must be the scene's, and `flow.w_top`
/// needs a scene without `flow.m_t`).
fn base_scenes() -> Vec<SceneDoc<Incline>> {
    let holdup = scene_text(|t| t.to_string());
    let dss = scene_text(|t| {
        t.replace(
            "theta = 1.0471975511965976 # pi/3",
            "d = 1.0\ns = 0.0\nsigma = 1.0",
        )
    });
    let wtop = scene_text(|t| t.replace("m_t = 6.77", "w_top = 0.3"));
    let harmonic = scene_text(|t| {
        let start = t.find("[vibration.statistical]").unwrap();
        let end = t.find("[flow]").unwrap();
        format!(
            "{}[vibration.harmonic]\nomega = 1.0\nsigma = 1.0\ng = 1.0\n[vibration.harmonic.t]\namplitude = 0.5\n[vibration.harmonic.n]\namplitude = 0.5\n[vibration.harmonic.tau]\namplitude = 0.0\n\n{}",
            &t[..start],
            &t[end..]
        )
    });
    [holdup, dss, wtop, harmonic]
        .iter()
        .map(|t| parse_scene::<Incline>(t).unwrap_or_else(|e| panic!("{e}\n{t}")))
        .collect()
}

/// A one-point sweep of `key` at the scene's own value (1 where the scene has none) runs in
/// one of `docs`: the key is neither unknown nor wrongly typed nor in conflict with the scene.
fn accepted(docs: &[SceneDoc<Incline>], key: &str) -> Result<(), Vec<CliError>> {
    let mut errors = Vec::new();
    for doc in docs {
        let resolved = toml::Table::try_from(&doc.scene).unwrap();
        let value = match lookup(&resolved, key) {
            Some(toml::Value::Float(v)) => *v,
            Some(toml::Value::Integer(v)) => *v as f64,
            _ => 1.0,
        };
        let spec = SweepSpec {
            axes: vec![Axis {
                key: key.into(),
                from: value,
                to: value,
                steps: 1,
                log: false,
            }],
            complement: None,
            same: Vec::new(),
        };
        match run_sweep(doc, &spec, false) {
            Ok(_) => return Ok(()),
            Err(e) => errors.push(e),
        }
    }
    Err(errors)
}

#[test]
fn every_listed_key_is_accepted_by_sweep() {
    let docs = base_scenes();
    let keys = listed_keys(&help_of(Some("sweep")));
    assert!(keys.len() >= 40, "{keys:?}");
    for key in &keys {
        if let Err(errors) = accepted(&docs, key) {
            panic!("listed key `{key}` refused by sweep: {errors:?}");
        }
    }
    // The check can fail: keys the format does not know, or that are not numbers.
    for bad in [
        "flow.phi",
        "material",
        "solver.preset",
        "vibration.statistical.alpha.x",
    ] {
        assert!(accepted(&docs, bad).is_err(), "{bad} accepted");
    }
}

/// The defaults the `--zero-tol` and `--zero-max-iterations` help states are those used.
#[test]
fn the_zero_defaults_in_the_help_are_the_settings_used() {
    let help = help_of(Some("sweep"));
    let d = granbc_cli::sweep::ZeroConfig::default();
    assert!(help.contains(&format!("[default: {:e};", d.x_tol)), "{help}");
    assert!(
        help.contains(&format!("[default: {};", d.max_iterations)),
        "{help}"
    );
}
