//! Where a scene comes from and how its text becomes a [`SceneFile`]: reading the file,
//! parsing the JSON (errors at their JSON path) and, for the `load_*` entry points,
//! validating it in the dimension it declares.

use crate::scene::{Scene, SceneError, SceneFile};
use std::path::{Path, PathBuf};

/// Where a scene came from: `label` names it in error messages (usually the path as given),
/// `base_dir` resolves relative paths inside it (asc terrain files).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneSource {
    pub label: String,
    pub base_dir: PathBuf,
}

impl SceneSource {
    pub fn new(label: impl Into<String>, base_dir: impl Into<PathBuf>) -> Self {
        Self {
            label: label.into(),
            base_dir: base_dir.into(),
        }
    }

    /// The source of a file on disk: label = the path as given, base = its directory.
    pub fn of_path(path: &Path) -> Self {
        let base = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        Self::new(path.display().to_string(), base)
    }
}

/// A scene in the dimension its file declares.
#[derive(Clone, Debug)]
pub enum AnyScene {
    Two(Scene<2>),
    Three(Scene<3>),
}

impl AnyScene {
    pub fn dimension(&self) -> usize {
        match self {
            AnyScene::Two(_) => 2,
            AnyScene::Three(_) => 3,
        }
    }
}

/// Parse a scene's JSON text (no semantic checks yet). A UTF-8 byte-order mark is accepted;
/// text after the scene's object (a second scene pasted after the first) is an error.
pub fn parse_scene_str(text: &str, source: &SceneSource) -> Result<SceneFile, SceneError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let de = &mut serde_json::Deserializer::from_str(text);
    let file: SceneFile = serde_path_to_error::deserialize(&mut *de).map_err(|e| {
        let path = e.path().to_string();
        let path = if path == "." { String::new() } else { path };
        let message = explain(text, &path, e.into_inner().to_string());
        SceneError::new(&source.label, path, message)
    })?;
    de.end().map_err(|e| {
        SceneError::new(
            &source.label,
            "",
            format!("text after the scene's closing brace ({e}): one scene per file"),
        )
    })?;
    Ok(file)
}

/// serde_json says only "expected value" when an enum (a `phase`, a `contact`, a law name)
/// is given a number, a boolean or an array: say which values it takes instead, found by
/// parsing the text again with a string that names no variant at that path.
fn explain(text: &str, path: &str, message: String) -> String {
    if !message.starts_with("expected value") || path.is_empty() {
        return message;
    }
    let Ok(mut v) = serde_json::from_str::<serde_json::Value>(text) else {
        return message;
    };
    let Some(slot) = value_at(&mut v, path) else {
        return message;
    };
    // The value as given, cut short: a 200 000-element array must not become the message.
    let mut given = slot.to_string();
    if let Some((k, _)) = given.char_indices().nth(40) {
        given = format!("{}…", &given[..k]);
    }
    *slot = serde_json::Value::String("\u{1}".into());
    let retry = serde_path_to_error::deserialize::<_, SceneFile>(v);
    match retry {
        Err(e) if e.path().to_string() == path => {
            let inner = e.into_inner().to_string();
            match inner.find("expected one of") {
                Some(k) => format!("got {given}, {}", &inner[k..]),
                None => message,
            }
        }
        _ => message,
    }
}

/// The value at a serde_path_to_error path such as `bodies[0].phase`.
fn value_at<'a>(v: &'a mut serde_json::Value, path: &str) -> Option<&'a mut serde_json::Value> {
    let mut cur = v;
    for part in path.split('.') {
        let (key, indices) = match part.find('[') {
            Some(k) => (&part[..k], &part[k..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            cur = cur.get_mut(key)?;
        }
        for idx in indices.split('[').filter(|s| !s.is_empty()) {
            let i: usize = idx.trim_end_matches(']').parse().ok()?;
            cur = cur.get_mut(i)?;
        }
    }
    Some(cur)
}

/// Read and parse a scene file; an unreadable file is an error with an empty JSON path.
pub fn read_scene_file(path: &Path) -> Result<(SceneFile, SceneSource), SceneError> {
    let source = SceneSource::of_path(path);
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneError::new(&source.label, "", format!("cannot read the file: {e}")))?;
    let file = parse_scene_str(&text, &source)?;
    Ok((file, source))
}

/// Read, parse and validate a scene file in the dimension it declares.
pub fn load_scene(path: &Path) -> Result<AnyScene, SceneError> {
    let (file, source) = read_scene_file(path)?;
    file.validate_any(&source)
}

/// Parse and validate scene text in the dimension it declares.
pub fn load_scene_str(text: &str, source: &SceneSource) -> Result<AnyScene, SceneError> {
    parse_scene_str(text, source)?.validate_any(source)
}
