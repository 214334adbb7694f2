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

/// What a scene key holds, as the scene type's serde schema declares it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum KeyKind {
    /// A floating-point number.
    Float,
    /// An integer.
    Integer,
    /// `true` or `false`.
    Bool,
    /// A string.
    Text,
    /// One of the named strings (a unit-variant enum such as `solver.preset`).
    Choice(Vec<&'static str>),
    /// A list or map (not a single value).
    Compound,
}

impl KeyKind {
    /// Numbers can be swept ([`set_key`] writes numbers).
    pub fn is_number(&self) -> bool {
        matches!(self, KeyKind::Float | KeyKind::Integer)
    }
}

/// One leaf key of a scene schema.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SchemaKey {
    /// The full dotted key, e.g. `vibration.statistical.alpha`.
    pub key: String,
    /// What it holds.
    pub kind: KeyKind,
    /// An `Option` in the scene type: absent means "not set" (a preset or the application
    /// decides), not a default value.
    pub optional: bool,
}

/// Bound on the tracing passes of [`schema`]: each pass but the last explores at least one
/// enum variant not seen before, so a schema with fewer than this many variants in all is
/// traced completely.
const MAX_SCHEMA_PASSES: usize = 256;

/// Every leaf key of the scene type `S`, in declaration order, generated from its serde
/// `Deserialize` implementation (so the list cannot drift from the format): the fields of each
/// struct, and of each variant of an externally tagged enum (`vibration.statistical.*`,
/// `vibration.harmonic.*`). `Option` fields are marked [`SchemaKey::optional`].
///
/// # Errors
/// [`CliError::BadValue`] (key `.`) when the type cannot be traced (a self-describing
/// `deserialize_any`, e.g. an untagged enum, gives no schema).
pub fn schema<S: DeserializeOwned>() -> Result<Vec<SchemaKey>, CliError> {
    let state = trace::State::default();
    for _ in 0..MAX_SCHEMA_PASSES {
        state.begin_pass();
        S::deserialize(trace::Tracer::root(&state)).map_err(|e| CliError::BadValue {
            key: ".".into(),
            message: format!("the scene schema cannot be listed: {e}"),
            line: None,
        })?;
        if !state.explored_new() {
            break;
        }
    }
    Ok(state.into_keys())
}

/// The numeric keys of application `A`'s scene ([`schema`]): what `sweep --param` accepts.
///
/// # Errors
/// As [`schema`].
pub fn sweepable_keys<A: Application>() -> Result<Vec<String>, CliError> {
    Ok(schema::<A::Scene>()?
        .into_iter()
        .filter(|k| k.kind.is_number())
        .map(|k| k.key)
        .collect())
}

/// The value at a dotted key of a document, if set.
pub fn lookup<'t>(table: &'t toml::Table, key: &str) -> Option<&'t toml::Value> {
    let mut parts = key.split('.');
    let mut v = table.get(parts.next()?)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

/// Where a value printed by `describe` came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The key is in the scene file.
    Scene,
    /// The key is absent: the scene type's default applies.
    Default,
}

impl Source {
    /// `(scene)` or `(default)`.
    pub fn mark(self) -> &'static str {
        match self {
            Source::Scene => "(scene)",
            Source::Default => "(default)",
        }
    }
}

/// One key of a parsed scene, as `describe` lists it.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneValue {
    /// The dotted key.
    pub key: String,
    /// The value the scene resolved to (TOML text); `None` for an optional key not set.
    pub value: Option<String>,
    /// Whether the file gave it.
    pub source: Source,
}

/// Every key of the parsed scene's schema ([`schema`]) whose table the scene uses (the
/// vibration form the scene does not use is left out), with the value the scene resolved to
/// and whether the file set it ([`Source::Scene`]: the key is in the file's table) or a default
/// applied ([`Source::Default`]).
///
/// # Errors
/// As [`schema`]; [`CliError::BadValue`] if the scene cannot be written back as TOML.
pub fn scene_values<A: Application>(doc: &SceneDoc<A>) -> Result<Vec<SceneValue>, CliError> {
    let resolved = toml::Table::try_from(&doc.scene).map_err(|e| CliError::BadValue {
        key: ".".into(),
        message: format!("the scene cannot be written back: {e}"),
        line: None,
    })?;
    let mut out = Vec::new();
    for k in schema::<A::Scene>()? {
        let parent_used = match k.key.rsplit_once('.') {
            None => true,
            Some((parent, _)) => lookup(&resolved, parent).is_some_and(toml::Value::is_table),
        };
        if !parent_used {
            continue;
        }
        let source = if lookup(&doc.table, &k.key).is_some() {
            Source::Scene
        } else {
            Source::Default
        };
        out.push(SceneValue {
            value: lookup(&resolved, &k.key).map(ToString::to_string),
            key: k.key,
            source,
        });
    }
    Ok(out)
}

/// A serde `Deserializer` that records the keys a type asks for instead of reading data.
mod trace {
    use super::{KeyKind, SchemaKey};
    use serde::de::{self, DeserializeSeed, IntoDeserializer, Visitor};
    use std::cell::RefCell;
    use std::collections::BTreeMap;

    #[derive(Debug)]
    pub(super) struct Error(String);

    impl std::fmt::Display for Error {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str(&self.0)
        }
    }

    impl std::error::Error for Error {}

    impl de::Error for Error {
        fn custom<T: std::fmt::Display>(msg: T) -> Self {
            Error(msg.to_string())
        }
    }

    /// What the passes have seen: the keys in first-seen order, and per enum path the
    /// variants explored.
    #[derive(Default)]
    pub(super) struct State {
        keys: RefCell<Vec<SchemaKey>>,
        variants: RefCell<BTreeMap<String, Vec<bool>>>,
        new_variant: RefCell<bool>,
    }

    impl State {
        pub(super) fn begin_pass(&self) {
            *self.new_variant.borrow_mut() = false;
        }

        pub(super) fn explored_new(&self) -> bool {
            *self.new_variant.borrow()
        }

        pub(super) fn into_keys(self) -> Vec<SchemaKey> {
            self.keys.into_inner()
        }

        fn record(&self, key: &str, kind: KeyKind, optional: bool) {
            let mut keys = self.keys.borrow_mut();
            match keys.iter_mut().find(|k| k.key == key) {
                Some(k) => k.optional |= optional,
                None => keys.push(SchemaKey {
                    key: key.to_string(),
                    kind,
                    optional,
                }),
            }
        }

        /// The variant to take at an enum: the first not explored yet (else the first).
        fn choose(&self, path: &str, count: usize) -> usize {
            let mut map = self.variants.borrow_mut();
            let seen = map.entry(path.to_string()).or_insert_with(|| vec![false; count]);
            match seen.iter().position(|s| !s) {
                Some(i) => {
                    seen[i] = true;
                    *self.new_variant.borrow_mut() = true;
                    i
                }
                None => 0,
            }
        }
    }

    #[derive(Clone, Copy)]
    pub(super) struct Tracer<'a> {
        state: &'a State,
        path: &'a str,
        optional: bool,
    }

    impl<'a> Tracer<'a> {
        pub(super) fn root(state: &'a State) -> Self {
            Tracer {
                state,
                path: "",
                optional: false,
            }
        }

        fn leaf(&self, kind: KeyKind) {
            if !self.path.is_empty() {
                self.state.record(self.path, kind, self.optional);
            }
        }

        fn child(&self, name: &str) -> String {
            if self.path.is_empty() {
                name.to_string()
            } else {
                format!("{}.{name}", self.path)
            }
        }
    }

    macro_rules! leaf {
        ($($method:ident => $kind:expr, $visit:ident($value:expr);)*) => {
            $(fn $method<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
                self.leaf($kind);
                visitor.$visit($value)
            })*
        };
    }

    impl<'de> de::Deserializer<'de> for Tracer<'_> {
        type Error = Error;

        fn deserialize_any<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Error> {
            Err(Error(format!("`{}` has no fixed type", self.path)))
        }

        leaf! {
            deserialize_bool => KeyKind::Bool, visit_bool(false);
            deserialize_i8 => KeyKind::Integer, visit_i8(1);
            deserialize_i16 => KeyKind::Integer, visit_i16(1);
            deserialize_i32 => KeyKind::Integer, visit_i32(1);
            deserialize_i64 => KeyKind::Integer, visit_i64(1);
            deserialize_u8 => KeyKind::Integer, visit_u8(1);
            deserialize_u16 => KeyKind::Integer, visit_u16(1);
            deserialize_u32 => KeyKind::Integer, visit_u32(1);
            deserialize_u64 => KeyKind::Integer, visit_u64(1);
            deserialize_f32 => KeyKind::Float, visit_f32(1.0);
            deserialize_f64 => KeyKind::Float, visit_f64(1.0);
            deserialize_char => KeyKind::Text, visit_char('a');
            deserialize_str => KeyKind::Text, visit_str("");
            deserialize_string => KeyKind::Text, visit_str("");
            deserialize_bytes => KeyKind::Compound, visit_bytes(&[]);
            deserialize_byte_buf => KeyKind::Compound, visit_bytes(&[]);
        }

        fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
            visitor.visit_some(Tracer {
                optional: true,
                ..self
            })
        }

        fn deserialize_unit<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
            visitor.visit_unit()
        }

        fn deserialize_unit_struct<V: Visitor<'de>>(
            self,
            _name: &'static str,
            visitor: V,
        ) -> Result<V::Value, Error> {
            visitor.visit_unit()
        }

        fn deserialize_newtype_struct<V: Visitor<'de>>(
            self,
            _name: &'static str,
            visitor: V,
        ) -> Result<V::Value, Error> {
            visitor.visit_newtype_struct(self)
        }

        fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
            self.leaf(KeyKind::Compound);
            visitor.visit_seq(de::value::SeqDeserializer::new(std::iter::empty::<f64>()))
        }

        fn deserialize_tuple<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, Error> {
            // A fixed-length list (e.g. `[f64; 2]`): one value, not a table of keys.
            self.leaf(KeyKind::Compound);
            visitor.visit_seq(de::value::SeqDeserializer::new(std::iter::repeat_n(1.0_f64, len)))
        }

        fn deserialize_tuple_struct<V: Visitor<'de>>(
            self,
            _name: &'static str,
            len: usize,
            visitor: V,
        ) -> Result<V::Value, Error> {
            self.deserialize_tuple(len, visitor)
        }

        fn deserialize_map<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
            self.leaf(KeyKind::Compound);
            visitor.visit_map(de::value::MapDeserializer::new(
                std::iter::empty::<(String, f64)>(),
            ))
        }

        fn deserialize_struct<V: Visitor<'de>>(
            self,
            _name: &'static str,
            fields: &'static [&'static str],
            visitor: V,
        ) -> Result<V::Value, Error> {
            visitor.visit_map(Fields {
                tracer: self,
                fields,
                next: 0,
            })
        }

        fn deserialize_enum<V: Visitor<'de>>(
            self,
            _name: &'static str,
            variants: &'static [&'static str],
            visitor: V,
        ) -> Result<V::Value, Error> {
            let Some(&variant) = variants.get(self.state.choose(self.path, variants.len())) else {
                return Err(Error(format!("`{}` is an enum without variants", self.path)));
            };
            visitor.visit_enum(Variant {
                tracer: self,
                variants,
                variant,
            })
        }

        fn deserialize_identifier<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
            visitor.visit_str("")
        }

        fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
            visitor.visit_unit()
        }
    }

    /// The fields of a struct, each traced at `path.field`.
    struct Fields<'a> {
        tracer: Tracer<'a>,
        fields: &'static [&'static str],
        next: usize,
    }

    impl<'de> de::MapAccess<'de> for Fields<'_> {
        type Error = Error;

        fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, Error> {
            match self.fields.get(self.next) {
                None => Ok(None),
                Some(&f) => seed
                    .deserialize(IntoDeserializer::<Error>::into_deserializer(f))
                    .map(Some),
            }
        }

        fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, Error> {
            let field = self.fields.get(self.next).copied().unwrap_or_default();
            self.next += 1;
            let path = self.tracer.child(field);
            seed.deserialize(Tracer {
                state: self.tracer.state,
                path: &path,
                optional: false,
            })
        }
    }

    /// The chosen variant of an enum: its content traced at `path.variant` (the externally
    /// tagged form of the scene format, `[vibration.statistical]`); a unit variant makes the
    /// enum a string choice.
    struct Variant<'a> {
        tracer: Tracer<'a>,
        variants: &'static [&'static str],
        variant: &'static str,
    }

    impl<'de, 'a> de::EnumAccess<'de> for Variant<'a> {
        type Error = Error;
        type Variant = Variant<'a>;

        fn variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<(S::Value, Self), Error> {
            let v = seed.deserialize(IntoDeserializer::<Error>::into_deserializer(self.variant))?;
            Ok((v, self))
        }
    }

    impl<'de> de::VariantAccess<'de> for Variant<'_> {
        type Error = Error;

        fn unit_variant(self) -> Result<(), Error> {
            self.tracer.leaf(KeyKind::Choice(self.variants.to_vec()));
            Ok(())
        }

        fn newtype_variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<S::Value, Error> {
            let path = self.tracer.child(self.variant);
            seed.deserialize(Tracer {
                state: self.tracer.state,
                path: &path,
                optional: false,
            })
        }

        fn tuple_variant<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, Error> {
            let path = self.tracer.child(self.variant);
            de::Deserializer::deserialize_tuple(
                Tracer {
                    state: self.tracer.state,
                    path: &path,
                    optional: false,
                },
                len,
                visitor,
            )
        }

        fn struct_variant<V: Visitor<'de>>(
            self,
            fields: &'static [&'static str],
            visitor: V,
        ) -> Result<V::Value, Error> {
            let path = self.tracer.child(self.variant);
            visitor.visit_map(Fields {
                tracer: Tracer {
                    state: self.tracer.state,
                    path: &path,
                    optional: false,
                },
                fields,
                next: 0,
            })
        }
    }
}
