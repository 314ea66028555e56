//! Hot reload: the scene file and the meshes and textures it names,
//! watched with `notify`.
//!
//! The folders holding the files are watched (not the files), so that an
//! editor that saves by writing a new file and renaming it over the old
//! one is seen too; events for other files in those folders are ignored.
//! The viewer waits [`SETTLE`] after the last event before it reloads, so a
//! save in several writes reloads once.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use notify::Watcher as _;

use crate::view::session::Session;

/// How long after the last change a reload waits.
pub(crate) const SETTLE: Duration = Duration::from_millis(150);

/// A `.gltf` model larger than this is not read for its buffer files (the
/// loader refuses what is too large; this only bounds the watcher's work).
const MAX_GLTF_READ: u64 = 64 << 20;

/// The files a scene file names, besides itself: every `path` (meshes) and
/// `texture` (mirror surfaces) string anywhere in `text`, resolved against
/// the scene file's folder, and the buffer files of the `.gltf` models
/// among them (their relative `buffers[].uri`). Text that is not JSON
/// names nothing.
pub(crate) fn named_files(scene: &Path, text: &str) -> Vec<PathBuf> {
    let folder = scene.parent().unwrap_or(Path::new("."));
    let mut found = Vec::new();
    if let Ok(value) = serde_json::from_str::<serde_json::Value>(text) {
        collect(&value, folder, &mut found);
    }
    let buffers: Vec<PathBuf> = found.iter().flat_map(|f| gltf_buffers(f)).collect();
    found.extend(buffers);
    found
}

/// The relative buffer files of the `.gltf` model at `path` (none for
/// other files, `data:` URIs, or a model that cannot be read).
fn gltf_buffers(path: &Path) -> Vec<PathBuf> {
    let is_gltf = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf"));
    let small = std::fs::metadata(path).is_ok_and(|m| m.len() <= MAX_GLTF_READ);
    if !(is_gltf && small) {
        return Vec::new();
    }
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    let Ok(value) = serde_json::from_str::<serde_json::Value>(&text) else {
        return Vec::new();
    };
    let folder = path.parent().unwrap_or(Path::new("."));
    value["buffers"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|b| b["uri"].as_str())
        .filter(|uri| !uri.contains(':'))
        .map(|uri| folder.join(uri))
        .collect()
}

fn collect(value: &serde_json::Value, folder: &Path, found: &mut Vec<PathBuf>) {
    match value {
        serde_json::Value::Object(map) => {
            for (key, v) in map {
                match (key.as_str(), v) {
                    ("path" | "texture", serde_json::Value::String(s)) => {
                        found.push(folder.join(s))
                    }
                    _ => collect(v, folder, found),
                }
            }
        }
        serde_json::Value::Array(items) => {
            for v in items {
                collect(v, folder, found);
            }
        }
        _ => {}
    }
}

/// A path made absolute (against the current folder) without touching the
/// file system beyond its folder: the file may not exist yet.
fn absolute(path: &Path) -> PathBuf {
    let folder = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let folder = folder
        .canonicalize()
        .unwrap_or_else(|_| folder.to_path_buf());
    match path.file_name() {
        Some(name) => folder.join(name),
        None => folder,
    }
}

/// Watches a set of files.
pub(crate) struct Watcher {
    inner: notify::RecommendedWatcher,
    events: mpsc::Receiver<notify::Result<notify::Event>>,
    files: BTreeSet<PathBuf>,
    folders: BTreeSet<PathBuf>,
}

impl Watcher {
    /// A watcher of nothing yet.
    pub(crate) fn new() -> Result<Watcher, String> {
        let (tx, events) = mpsc::channel();
        let inner = notify::recommended_watcher(move |event| {
            let _ = tx.send(event);
        })
        .map_err(|e| format!("cannot watch files: {e}"))?;
        Ok(Watcher {
            inner,
            events,
            files: BTreeSet::new(),
            folders: BTreeSet::new(),
        })
    }

    /// Watches exactly `files` from now on. Returns the folders that could
    /// not be watched, with why.
    pub(crate) fn watch(&mut self, files: &[PathBuf]) -> Vec<String> {
        self.files = files.iter().map(|f| absolute(f)).collect();
        let wanted: BTreeSet<PathBuf> = self
            .files
            .iter()
            .filter_map(|f| f.parent().map(Path::to_path_buf))
            .collect();
        for gone in self.folders.difference(&wanted) {
            let _ = self.inner.unwatch(gone);
        }
        let mut failures = Vec::new();
        let mut watched = BTreeSet::new();
        for folder in &wanted {
            if self.folders.contains(folder) {
                watched.insert(folder.clone());
                continue;
            }
            match self
                .inner
                .watch(folder, notify::RecursiveMode::NonRecursive)
            {
                Ok(()) => {
                    watched.insert(folder.clone());
                }
                Err(e) => failures.push(format!("cannot watch {}: {e}", folder.display())),
            }
        }
        self.folders = watched;
        failures
    }

    /// Whether a watched file changed since the last call (events for
    /// other files are dropped).
    pub(crate) fn changed(&self) -> bool {
        let mut changed = false;
        while let Ok(event) = self.events.try_recv() {
            let Ok(event) = event else {
                // The watcher lost track (e.g. an overflow): reload to be sure.
                changed = true;
                continue;
            };
            if matches!(event.kind, notify::EventKind::Access(_)) {
                continue;
            }
            changed |= event
                .paths
                .iter()
                .any(|p| self.files.contains(&absolute(p)));
        }
        changed
    }
}

/// The session's scene file watched with what it names, and its reload
/// once a change settled.
pub(crate) struct SceneWatch {
    path: PathBuf,
    watcher: Watcher,
    /// When the reload is due.
    due: Option<Instant>,
}

impl SceneWatch {
    /// Watches the scene file at `path` and the files it names: the watch
    /// (`None` where nothing can be watched) and what to tell the user
    /// (empty when every folder is watched).
    pub(crate) fn new(path: &Path) -> (Option<SceneWatch>, String) {
        match Watcher::new() {
            Ok(mut watcher) => {
                let status = watcher.watch(&scene_files(path)).join("; ");
                let watch = SceneWatch {
                    path: path.to_path_buf(),
                    watcher,
                    due: None,
                };
                (Some(watch), status)
            }
            Err(e) => (None, format!("no hot reload: {e}")),
        }
    }

    /// Whether a watched file changed and the reload is still to come.
    pub(crate) fn due(&self) -> bool {
        self.due.is_some()
    }

    /// Reloads `session` once a watched file changed and [`SETTLE`] passed,
    /// and watches what the scene names now: the folders that could not be
    /// watched then, if any.
    pub(crate) fn reload_if_due(&mut self, session: &mut Session) -> Option<String> {
        if self.watcher.changed() {
            self.due = Some(Instant::now() + SETTLE);
        }
        if self.due.is_none_or(|t| Instant::now() < t) {
            return None;
        }
        self.due = None;
        session.reload();
        let failures = self.watcher.watch(&scene_files(&self.path));
        (!failures.is_empty()).then(|| failures.join("; "))
    }
}

/// The scene file and the files it names.
fn scene_files(path: &Path) -> Vec<PathBuf> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let mut files = vec![path.to_path_buf()];
    files.extend(named_files(path, &text));
    files
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_files_are_every_path_and_texture_resolved_against_the_scene_folder() {
        let text = r#"{"objects": [{"kind": "mesh", "path": "models/a.obj"}, {"kind": "box"}],
                       "mirrors": [{"surface": {"texture": "t.png"}}], "path": 3}"#;
        assert_eq!(
            named_files(Path::new("/s/scene.json"), text),
            vec![PathBuf::from("/s/models/a.obj"), PathBuf::from("/s/t.png")]
        );
        assert!(named_files(Path::new("/s/scene.json"), "{ not json").is_empty());
    }

    #[test]
    fn a_gltf_model_names_its_buffer_files_too() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("m")).unwrap();
        std::fs::write(
            dir.path().join("m/a.gltf"),
            r#"{"buffers": [{"uri": "a.bin", "byteLength": 4},
                            {"uri": "data:application/octet-stream;base64,AAAA", "byteLength": 3}]}"#,
        )
        .unwrap();
        let scene = dir.path().join("s.json");
        let text = r#"{"objects": [{"kind": "mesh", "path": "m/a.gltf"}]}"#;
        assert_eq!(
            named_files(&scene, text),
            vec![dir.path().join("m/a.gltf"), dir.path().join("m/a.bin")]
        );
    }

    #[test]
    fn a_change_of_a_watched_file_is_seen_and_others_are_not() {
        let dir = tempfile::tempdir().unwrap();
        let watched = dir.path().join("scene.json");
        let other = dir.path().join("other.txt");
        std::fs::write(&watched, "1").unwrap();
        let mut w = Watcher::new().unwrap();
        assert!(w.watch(std::slice::from_ref(&watched)).is_empty());
        let seen = |w: &Watcher| {
            // Events arrive from the watcher's thread: poll for a while.
            (0..40).any(|_| {
                std::thread::sleep(Duration::from_millis(50));
                w.changed()
            })
        };
        std::fs::write(&other, "x").unwrap();
        assert!(!seen(&w));
        // A save by rename, as editors do.
        let temp = dir.path().join(".scene.json.tmp");
        std::fs::write(&temp, "2").unwrap();
        std::fs::rename(&temp, &watched).unwrap();
        assert!(seen(&w));
    }
}
