//! Nothing panics on any input: arbitrary bytes, and valid scenes with
//! values replaced, fields removed or added. Scenes that pass validation are
//! traced at a few pixels, which must not panic either.

use proptest::prelude::*;
use serde_json::Value;
use speculum_scene::{Scene, Tracer};

const BASES: [&str; 4] = [
    include_str!("../../../scenes/mirror-room.json"),
    include_str!("../../../scenes/corridor.json"),
    include_str!("../../../scenes/floor-mirror.json"),
    include_str!("../../../scenes/orientation.json"),
];

/// Every JSON pointer into `v`.
fn pointers(v: &Value, prefix: String, out: &mut Vec<String>) {
    match v {
        Value::Object(map) => {
            for (k, child) in map {
                let p = format!("{prefix}/{k}");
                out.push(p.clone());
                pointers(child, p, out);
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                let p = format!("{prefix}/{i}");
                out.push(p.clone());
                pointers(child, p, out);
            }
        }
        _ => {}
    }
}

fn replacement() -> impl Strategy<Value = Value> {
    prop_oneof![
        any::<f64>()
            .prop_filter("finite", |f| f.is_finite())
            .prop_map(Value::from),
        prop_oneof![
            Just(0.0),
            Just(-0.0),
            Just(1.0),
            Just(-1.0),
            Just(1e39),
            Just(-1e39),
            Just(1e-40),
            Just(180.0)
        ]
        .prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        any::<u32>().prop_map(Value::from),
        Just(Value::Null),
        Just(Value::Bool(true)),
        "[a-z_]{0,12}".prop_map(Value::from),
        prop::collection::vec(-3.0f64..3.0, 0..6).prop_map(Value::from),
        prop::collection::vec(prop::collection::vec(-3.0f64..3.0, 3), 0..6)
            .prop_map(|v| Value::from(v.into_iter().map(Value::from).collect::<Vec<_>>())),
        Just(serde_json::json!({"kind": "mesh", "path": "nonexistent.obj", "color": [1, 1, 1]})),
    ]
}

#[derive(Debug, Clone)]
enum Edit {
    Replace(usize, Value),
    Remove(usize),
    AddKey(usize, String, Value),
    /// Adds a small amount to a number: mostly keeps the scene valid, so the
    /// tracer runs on odd but accepted geometry.
    Nudge(usize, f64),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), replacement()).prop_map(|(i, v)| Edit::Replace(i, v)),
        any::<usize>().prop_map(Edit::Remove),
        (any::<usize>(), "[a-z_]{1,10}", replacement()).prop_map(|(i, k, v)| Edit::AddKey(i, k, v)),
        (any::<usize>(), -2.0f64..2.0).prop_map(|(i, d)| Edit::Nudge(i, d)),
        (any::<usize>(), -2.0f64..2.0).prop_map(|(i, d)| Edit::Nudge(i, d)),
    ]
}

fn apply(v: &mut Value, e: &Edit) {
    let mut ps = Vec::new();
    pointers(v, String::new(), &mut ps);
    if ps.is_empty() {
        return;
    }
    match e {
        Edit::Replace(i, new) => {
            if let Some(slot) = v.pointer_mut(&ps[i % ps.len()]) {
                *slot = new.clone();
            }
        }
        Edit::Remove(i) => {
            let p = &ps[i % ps.len()];
            let (parent, key) = p.rsplit_once('/').unwrap_or(("", p));
            match v.pointer_mut(parent) {
                Some(Value::Object(map)) => {
                    map.remove(key);
                }
                Some(Value::Array(items)) => {
                    if let Ok(k) = key.parse::<usize>()
                        && k < items.len()
                    {
                        items.remove(k);
                    }
                }
                _ => {}
            }
        }
        Edit::Nudge(i, delta) => {
            let numbers: Vec<&String> = ps
                .iter()
                .filter(|p| v.pointer(p).is_some_and(Value::is_f64))
                .collect();
            if !numbers.is_empty()
                && let Some(slot) = v.pointer_mut(numbers[i % numbers.len()])
            {
                *slot = Value::from(slot.as_f64().unwrap_or(0.0) + delta);
            }
        }
        Edit::AddKey(i, key, new) => {
            let p = &ps[i % ps.len()];
            if let Some(Value::Object(map)) = v.pointer_mut(p) {
                map.insert(key.clone(), new.clone());
            }
        }
    }
}

fn check(text: &str) {
    if let Ok(scene) = Scene::from_json_str(text, "fuzz/scene.json") {
        let t = Tracer::new(&scene);
        let (w, h) = (scene.camera.width, scene.camera.height);
        for (x, y) in [(0, 0), (w / 2, h / 2), (w - 1, h - 1), (w / 3, 2 * h / 3)] {
            let hit = t.trace_pixel(x, y);
            assert!(hit.mirror_path.len() <= scene.max_bounces as usize);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn json_like_text_never_panics(text in r#"[\{\}\[\]":,0-9a-z .eE+-]{0,200}"#) {
        check(&text);
    }

    #[test]
    fn mutated_valid_scenes_never_panic(
        base in 0..BASES.len(),
        edits in prop::collection::vec(edit(), 1..4),
    ) {
        let mut v: Value = serde_json::from_str(BASES[base]).unwrap();
        for e in &edits {
            apply(&mut v, e);
        }
        check(&v.to_string());
    }

    #[test]
    fn truncated_valid_scenes_never_panic(base in 0..BASES.len(), cut in any::<usize>()) {
        let text = BASES[base];
        let mut end = cut % (text.len() + 1);
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        check(&text[..end]);
    }
}
