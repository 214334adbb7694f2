//! A scene file names its application (`application = "…"`, default `incline`): the command
//! dispatches on it, refuses an unknown one by name, and keeps line numbers of later keys.

use crate::example;
use granbc_cli::CliError;
use granbc_cli::app::{APPLICATIONS, DEFAULT_APPLICATION};
use granbc_cli::incline::Incline;
use granbc_cli::scene_io::{application_of, parse_scene};

fn fig09() -> String {
    std::fs::read_to_string(example("fig4_09_three_flows")).unwrap()
}

#[test]
fn the_examples_name_their_application_and_a_missing_key_means_incline() {
    let text = fig09();
    assert_eq!(application_of(&text).unwrap(), "incline");
    assert_eq!(DEFAULT_APPLICATION, "incline");
    assert!(APPLICATIONS.contains(&"incline"));
    let without: String = text
        .lines()
        .filter(|l| !l.starts_with("application"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(application_of(&without).unwrap(), "incline");
    // The same scene either way; the document handed to sweeps has no `application` key.
    let a = parse_scene::<Incline>(&text).unwrap();
    let b = parse_scene::<Incline>(&without).unwrap();
    assert_eq!(a.scene, b.scene);
    assert!(!a.table.contains_key("application"));
    assert_eq!(a.table, b.table);
}

#[test]
fn an_unknown_or_mistyped_application_is_refused_by_name() {
    let text = fig09().replace("application = \"incline\"", "application = \"sieve-moon\"");
    assert_eq!(application_of(&text).unwrap(), "sieve-moon");
    let e = parse_scene::<Incline>(&text).unwrap_err();
    assert_eq!(e.key(), Some("application"), "{e}");
    assert!(e.to_string().contains("sieve-moon"), "{e}");
    assert_eq!(e.exit_code(), 2);
    let e = granbc_cli::app::with_application("sieve-moon", Probe).unwrap_err();
    assert!(
        matches!(e, CliError::BadValue { ref key, .. } if key == "application"),
        "{e}"
    );
    assert!(e.to_string().contains("one of incline"), "{e}");
    let e = application_of(&fig09().replace("application = \"incline\"", "application = 3")).unwrap_err();
    assert_eq!(e.key(), Some("application"), "{e}");
}

/// A visitor that only reports which application it was called with.
struct Probe;
impl granbc_cli::app::AppVisitor for Probe {
    type Output = &'static str;
    fn visit<A: granbc_cli::app::Application>(self) -> &'static str {
        A::NAME
    }
}

#[test]
fn dispatch_reaches_the_named_application() {
    assert_eq!(
        granbc_cli::app::with_application("incline", Probe).unwrap(),
        "incline"
    );
}

#[test]
fn line_numbers_survive_the_application_key() {
    let text: String = fig09()
        .lines()
        .map(|l| {
            if l == "m_t = 6.6" {
                "m_t = 6.6\nmt = 3\n".to_string()
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let line = text.lines().position(|l| l == "mt = 3").unwrap() + 1;
    match parse_scene::<Incline>(&text).unwrap_err() {
        CliError::UnknownKey {
            key, line: Some(l), ..
        } => {
            assert_eq!(key, "flow.mt");
            assert_eq!(l, line);
        }
        other => panic!("{other}"),
    }
}
