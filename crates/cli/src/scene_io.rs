//! Scene files: TOML text → the application it names ([`crate::app`]) and its validated
//! scene, with errors that name the dotted key, and edits of one key (for sweeps) on the
//! parsed document.

use crate::CliError;
use crate::app::{APPLICATION_KEY, Application, DEFAULT_APPLICATION};
use serde::de::DeserializeOwned;
use std::path::Path;

/// A scene as read from a file: the parsed document without the `application` key (edited
/// by sweeps) and the scene it deserializes to.
#[derive(Debug)]
pub struct SceneDoc<A: Application> {
    /// The TOML document (without [`APPLICATION_KEY`]).
    pub table: toml::Table,
    /// The scene (already validated by [`Application::validate`]).
    pub scene: A::Scene,
}

impl<A: Application> Clone for SceneDoc<A> {
    fn clone(&self) -> Self {
        SceneDoc {
            table: self.table.clone(),
            scene: self.scene.clone(),
        }
    }
}

fn syntax(e: impl std::fmt::Display) -> CliError {
    CliError::Syntax {
        message: e.to_string(),
    }
}

/// The application a scene text names in its top-level `application` key
/// ([`DEFAULT_APPLICATION`] without one).
///
/// # Errors
/// [`CliError::Syntax`] for text that is not TOML; [`CliError::BadValue`] (key
/// `application`) for a value that is not a string.
pub fn application_of(text: &str) -> Result<String, CliError> {
    let table: toml::Table = text.parse().map_err(syntax)?;
    match table.get(APPLICATION_KEY) {
        None => Ok(DEFAULT_APPLICATION.to_string()),
        Some(toml::Value::String(name)) => Ok(name.clone()),
        Some(other) => Err(CliError::BadValue {
            key: APPLICATION_KEY.into(),
            message: format!("takes the name of an application as a string, got {other}"),
            line: None,
        }),
    }
}

/// The text with the top-level `application = …` entry blanked (spaces, newlines kept), so
/// that the application's scene type, which refuses unknown keys, reads the rest with the
/// same line numbers.
fn without_application_key(text: &str) -> Result<String, CliError> {
    let doc = toml::de::DeTable::parse(text).map_err(syntax)?;
    let Some((key, value)) = doc
        .get_ref()
        .iter()
        .find(|(k, _)| k.get_ref().as_ref() == APPLICATION_KEY)
    else {
        return Ok(text.to_string());
    };
    let range = key.span().start..value.span().end;
    let mut bytes = text.as_bytes().to_vec();
    for b in &mut bytes[range] {
        if *b != b'\n' {
            *b = b' ';
        }
    }
    // Only ASCII bytes inside the entry's span were replaced by ASCII spaces.
    String::from_utf8(bytes).map_err(syntax)
}

/// 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|b| **b == b'\n')
        .count()
        + 1
}

/// The text between the first pair of backticks in `s`.
fn backticked(s: &str) -> Option<&str> {
    let a = s.find('`')?;
    let b = s[a + 1..].find('`')?;
    Some(&s[a + 1..a + 1 + b])
}

/// Deserializes a scene from TOML text without validating it. An unknown key becomes
/// [`CliError::UnknownKey`] with its full dotted path; a wrongly typed value
/// [`CliError::BadValue`] naming its key.
///
/// # Errors
/// [`CliError::Syntax`], [`CliError::UnknownKey`], [`CliError::BadValue`].
pub fn deserialize_scene<S: DeserializeOwned>(text: &str) -> Result<S, CliError> {
    let stripped = without_application_key(text)?;
    let text = stripped.as_str();
    let de = toml::Deserializer::parse(text).map_err(syntax)?;
    serde_path_to_error::deserialize::<_, S>(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let line = inner.span().map(|s| line_of(text, s.start));
        let message = inner.message().to_string();
        let join = |leaf: &str| {
            if path == "." || path.is_empty() {
                leaf.to_string()
            } else {
                format!("{path}.{leaf}")
            }
        };
        if let Some(rest) = message.strip_prefix("unknown field ") {
            let field = backticked(rest).unwrap_or(rest);
            let allowed = rest
                .split_once("expected ")
                .map_or("none".to_string(), |(_, a)| a.replace("one of ", ""));
            // The path already ends with the unknown field (serde_path_to_error records
            // the key before the field visitor refuses it).
            let key = if path == field || path.ends_with(&format!(".{field}")) {
                path.clone()
            } else {
                join(field)
            };
            CliError::UnknownKey { key, allowed, line }
        } else if let Some(rest) = message.strip_prefix("unknown variant ") {
            let allowed = rest
                .split_once("expected ")
                .map_or("none".to_string(), |(_, a)| a.replace("one of ", ""));
            CliError::UnknownKey {
                key: join(backticked(rest).unwrap_or(rest)),
                allowed,
                line,
            }
        } else if let Some(rest) = message.strip_prefix("missing field ") {
            CliError::BadValue {
                key: join(backticked(rest).unwrap_or(rest)),
                message: "required key is missing".into(),
                line,
            }
        } else {
            CliError::BadValue {
                key: path,
                message,
                line,
            }
        }
    })
}

/// Parses and validates a scene of application `A` from TOML text.
///
/// # Errors
/// As [`deserialize_scene`]; [`CliError::BadValue`] (key `application`) when the text names
/// another application; and the range errors of [`Application::validate`], which name the
/// scene keys ([`CliError::OutOfRange`], [`CliError::KeyChoice`]).
pub fn parse_scene<A: Application>(text: &str) -> Result<SceneDoc<A>, CliError> {
    let name = application_of(text)?;
    if name != A::NAME {
        return Err(CliError::BadValue {
            key: APPLICATION_KEY.into(),
            message: format!("the scene is for `{name}`, not `{}`", A::NAME),
            line: None,
        });
    }
    let mut table: toml::Table = text.parse().map_err(syntax)?;
    table.remove(APPLICATION_KEY);
    let scene: A::Scene = deserialize_scene(text)?;
    A::validate(&scene)?;
    Ok(SceneDoc { table, scene })
}

/// Reads a scene file: its text and the application it names.
///
/// # Errors
/// [`CliError::Io`] and those of [`application_of`].
pub fn read_scene(path: &Path) -> Result<(String, String), CliError> {
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let name = application_of(&text)?;
    Ok((text, name))
}

/// Reads and validates a scene file of application `A`.
///
/// # Errors
/// [`CliError::Io`] and those of [`parse_scene`].
pub fn load_scene<A: Application>(path: &Path) -> Result<SceneDoc<A>, CliError> {
    parse_scene(&read_scene(path)?.0)
}

/// The document path of a dotted scene key: `vibration.alpha` (the variant omitted) means
/// the parameter of whichever vibration form the scene uses.
fn resolve(table: &toml::Table, key: &str) -> Vec<String> {
    let mut parts: Vec<String> = key.split('.').map(str::to_string).collect();
    if parts.len() == 2 && parts[0] == "vibration" && parts[1] != "statistical" && parts[1] != "harmonic" {
        let variant = table
            .get("vibration")
            .and_then(|v| v.as_table())
            .and_then(|t| t.keys().next().cloned())
            .unwrap_or_else(|| "statistical".to_string());
        parts.insert(1, variant);
    }
    parts
}

/// The canonical dotted form of a sweep key for this document (`vibration.alpha` →
/// `vibration.statistical.alpha`).
pub fn canonical_key(table: &toml::Table, key: &str) -> String {
    resolve(table, key).join(".")
}

/// Sets the dotted key to `value` in the document (creating tables on the way), as an integer
/// when `value` is integral and the key is an integer or not set yet, else as a float (an
/// integer key given a fractional value is then refused by the scene, naming the key).
///
/// # Errors
/// [`CliError::BadValue`] when a prefix of the key is not a table.
pub fn set_key(table: &mut toml::Table, key: &str, value: f64) -> Result<(), CliError> {
    let parts = resolve(table, key);
    let bad = |message: String| CliError::BadValue {
        key: key.to_string(),
        message,
        line: None,
    };
    if parts.iter().any(String::is_empty) {
        return Err(bad("empty key segment".into()));
    }
    let (leaf, prefix) = parts.split_last().ok_or_else(|| bad("empty key".into()))?;
    let mut t = table;
    for p in prefix {
        let entry = t
            .entry(p.clone())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = entry
            .as_table_mut()
            .ok_or_else(|| bad(format!("`{p}` is not a table")))?;
    }
    // An integral value is written as an integer where the document has an integer or no
    // value yet (an integer key needs it, a float key reads it: `solver.scan.points`, absent
    // from most scenes, swept 24, 48, 72); anything else as a float, which the scene type then
    // accepts or refuses by key (`phi_deg = 25` in a file can be swept to 22.5).
    let integral = value.fract() == 0.0 && value.abs() <= 9.0e15;
    let new = match t.get(leaf) {
        Some(toml::Value::Integer(_)) | None if integral => toml::Value::Integer(value as i64),
        _ => toml::Value::Float(value),
    };
    t.insert(leaf.clone(), new);
    Ok(())
}

/// A scene from an edited document (serialized back to TOML and parsed, so that every error
/// has the same form as for a file).
///
/// # Errors
/// As [`parse_scene`].
pub fn scene_from_table<A: Application>(table: &toml::Table) -> Result<A::Scene, CliError> {
    let text = toml::to_string(table).map_err(syntax)?;
    let scene: A::Scene = deserialize_scene(&text)?;
    A::validate(&scene)?;
    Ok(scene)
}
