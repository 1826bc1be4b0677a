//! The layers of the editor and of the renderer, read from their source. Every file of
//! `src/app/` uses only its own layer and those below it (document < action < viewport <
//! files < ui < `app/mod.rs`), and the two lowest know no egui; every file of `src/render/`
//! uses only its own room and those below it (error < visibility < shaders < device < passes
//! < frame < tools < `render/mod.rs`). In neither do files import each other in a loop.
//!
//! A file's imports are the paths it names outside comments: `crate::app::…` (or
//! `crate::render::…`), `super::…`, `self::…` and its own submodules, each resolved to the
//! file that defines what the path reaches (a module's file, or the file of the module an
//! item is taken from).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A part of the crate read here: its module below `crate` and its layers from the bottom up
/// (its `mod.rs` wires them all, above every one).
struct Part {
    name: &'static str,
    layers: &'static [&'static str],
}

/// The editor.
const APP: Part = Part {
    name: "app",
    layers: &["document", "action", "viewport", "files", "ui"],
};

/// The renderer's rooms.
const RENDER: Part = Part {
    name: "render",
    layers: &[
        "error",
        "visibility",
        "shaders",
        "device",
        "passes",
        "frame",
        "tools",
    ],
};

/// A module path below the part ("viewport::gizmo"; "" is the part itself) and its file.
fn modules(part: &Part) -> BTreeMap<String, PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("src")
        .join(part.name);
    let mut out = BTreeMap::new();
    let mut stack = vec![root.clone()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("a folder of src") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path.strip_prefix(&root).expect("below the part's folder");
                let mut parts: Vec<String> = rel
                    .iter()
                    .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_owned())
                    .collect();
                if parts.last().is_some_and(|p| p == "mod") {
                    parts.pop();
                }
                out.insert(parts.join("::"), path);
            }
        }
    }
    out
}

/// The code of a file without its comments, string literals and unit tests (an inline
/// `mod tests` whose `super` is the file itself).
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap_or_default();
    let mut out = String::new();
    for line in text.lines() {
        let mut kept = String::new();
        let mut chars = line.chars().peekable();
        let mut in_string = false;
        while let Some(c) = chars.next() {
            if in_string {
                if c == '\\' {
                    chars.next();
                } else if c == '"' {
                    in_string = false;
                }
                continue;
            }
            if c == '/' && chars.peek() == Some(&'/') {
                break;
            }
            if c == '"' {
                in_string = true;
                continue;
            }
            kept.push(c);
        }
        out.push_str(&kept);
        out.push('\n');
    }
    out
}

/// The paths a file of `part` names, each as segments from the part ("viewport", "gizmo",
/// "Drag"), with `use` groups (`{a, b::c}`) expanded one level.
fn paths(part: &str, module: &str, text: &str, children: &BTreeSet<String>) -> Vec<Vec<String>> {
    let here: Vec<String> = module
        .split("::")
        .filter(|s| !s.is_empty())
        .map(str::to_owned)
        .collect();
    // A mod.rs file is its folder's module, so `super` from it is the folder's parent; an
    // inline `mod` is not followed (name its paths from the part's root instead).
    let text = code(text);
    let mut out = Vec::new();
    let bytes: Vec<char> = text.chars().collect();
    let word = |i: usize| -> (String, usize) {
        let mut j = i;
        while j < bytes.len() && (bytes[j].is_alphanumeric() || bytes[j] == '_') {
            j += 1;
        }
        (bytes[i..j].iter().collect(), j)
    };
    let mut i = 0;
    while i < bytes.len() {
        let starts_word = i == 0 || !(bytes[i - 1].is_alphanumeric() || bytes[i - 1] == '_');
        if !starts_word || !(bytes[i].is_alphabetic() || bytes[i] == '_') {
            i += 1;
            continue;
        }
        let (first, mut j) = word(i);
        let prefix_colons = i >= 2 && bytes[i - 1] == ':' && bytes[i - 2] == ':';
        let rooted = ["crate", "super", "self"].contains(&first.as_str())
            || (!prefix_colons && children.contains(&first));
        // A path goes on with `::` (a field `name: Type` named like a module is not one).
        if !rooted || bytes.get(j) != Some(&':') || bytes.get(j + 1) != Some(&':') {
            i = j.max(i + 1);
            continue;
        }
        // Collect `a::b::c` and a following group.
        let mut segments = vec![first];
        let mut groups: Vec<Vec<String>> = Vec::new();
        while j + 1 < bytes.len() && bytes[j] == ':' && bytes[j + 1] == ':' {
            j += 2;
            if j < bytes.len() && bytes[j] == '{' {
                let end = (j..bytes.len())
                    .find(|&k| bytes[k] == '}')
                    .unwrap_or(bytes.len());
                let inner: String = bytes[j + 1..end].iter().collect();
                for part in inner.split(',') {
                    let part: Vec<String> = part
                        .split("::")
                        .map(|s| s.trim().trim_start_matches('{').trim().to_owned())
                        .filter(|s| !s.is_empty())
                        .collect();
                    if !part.is_empty() {
                        groups.push(part);
                    }
                }
                j = end;
                break;
            }
            let (w, k) = word(j);
            if w.is_empty() {
                break;
            }
            segments.push(w);
            j = k;
        }
        i = j.max(i + 1);
        // Resolve to segments from `app`.
        let mut base: Vec<String> = Vec::new();
        let mut rest = segments.iter().peekable();
        match rest.peek().map(|s| s.as_str()) {
            Some("crate") => {
                rest.next();
                if rest.next().map(String::as_str) != Some(part) {
                    continue;
                }
            }
            Some("super") => {
                base.clone_from(&here);
                while rest.peek().map(|s| s.as_str()) == Some("super") {
                    rest.next();
                    if base.pop().is_none() {
                        break;
                    }
                }
            }
            Some("self") => {
                rest.next();
                base.clone_from(&here);
            }
            _ => base.clone_from(&here),
        }
        base.extend(rest.cloned());
        if groups.is_empty() {
            out.push(base);
        } else {
            for g in groups {
                let mut p = base.clone();
                if g.first().map(String::as_str) != Some("self") {
                    p.extend(g);
                }
                out.push(p);
            }
        }
    }
    out
}

/// The module (file) a path reaches: its longest prefix that is a module.
fn target(path: &[String], modules: &BTreeMap<String, PathBuf>) -> Option<String> {
    (0..=path.len())
        .rev()
        .map(|n| path[..n].join("::"))
        .find(|m| modules.contains_key(m))
}

/// The layer of a module: its place in the part's layers, or past them for its `mod.rs`.
fn layer(part: &Part, module: &str) -> usize {
    let top = module.split("::").next().unwrap_or_default();
    part.layers
        .iter()
        .position(|l| *l == top)
        .unwrap_or(part.layers.len())
}

/// Every import between files of the part: (from, to).
fn imports(part: &Part) -> BTreeSet<(String, String)> {
    let modules = modules(part);
    let mut edges = BTreeSet::new();
    for (module, file) in &modules {
        let text = std::fs::read_to_string(file).expect("source");
        // Its own submodules, named without `self::`.
        let prefix = if module.is_empty() {
            String::new()
        } else {
            format!("{module}::")
        };
        let children: BTreeSet<String> = modules
            .keys()
            .filter_map(|m| m.strip_prefix(&prefix))
            .filter(|m| !m.is_empty() && !m.contains("::"))
            .map(str::to_owned)
            .collect();
        for p in paths(part.name, module, &text, &children) {
            if let Some(t) = target(&p, &modules)
                && &t != module
            {
                edges.insert((module.clone(), t));
            }
        }
    }
    edges
}

/// The imports of `part` from a lower layer up (after checking the reader found at least
/// `at_least` imports).
fn upward(part: &Part, at_least: usize) -> Vec<(String, String)> {
    let edges = imports(part);
    assert!(
        edges.len() >= at_least,
        "the reader found only {} imports in src/{}: {edges:?}",
        edges.len(),
        part.name
    );
    edges
        .into_iter()
        .filter(|(from, to)| layer(part, to) > layer(part, from))
        .collect()
}

#[test]
fn no_layer_uses_one_above_it() {
    let up = upward(&APP, 40);
    assert!(up.is_empty(), "imports from a lower layer up: {up:#?}");
}

#[test]
fn no_room_of_the_renderer_uses_one_above_it() {
    let up = upward(&RENDER, 60);
    assert!(up.is_empty(), "imports from a lower room up: {up:#?}");
}

/// Depth-first search from `n`; a back edge closes a loop.
fn visit<'a>(
    n: &'a str,
    graph: &BTreeMap<&'a str, Vec<&'a str>>,
    state: &mut BTreeMap<&'a str, u8>,
    stack: &mut Vec<&'a str>,
    loops: &mut Vec<Vec<String>>,
) {
    state.insert(n, 1);
    stack.push(n);
    for &m in graph.get(n).map_or(&[][..], Vec::as_slice) {
        match state.get(m) {
            Some(1) => {
                let from = stack.iter().position(|&s| s == m).unwrap_or(0);
                loops.push(stack[from..].iter().map(|s| (*s).to_owned()).collect());
            }
            Some(_) => {}
            None => visit(m, graph, state, stack, loops),
        }
    }
    stack.pop();
    state.insert(n, 2);
}

/// The loops among the files of `part`.
fn loops(part: &Part) -> Vec<Vec<String>> {
    let edges = imports(part);
    let mut graph: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for (a, b) in &edges {
        graph.entry(a).or_default().push(b);
    }
    let mut state = BTreeMap::new();
    let mut loops = Vec::new();
    for &n in graph.keys() {
        if !state.contains_key(n) {
            visit(n, &graph, &mut state, &mut Vec::new(), &mut loops);
        }
    }
    loops
}

#[test]
fn no_files_of_the_editor_import_each_other_in_a_loop() {
    let loops = loops(&APP);
    assert!(loops.is_empty(), "import loops in src/app: {loops:#?}");
}

#[test]
fn no_files_of_the_renderer_import_each_other_in_a_loop() {
    let loops = loops(&RENDER);
    assert!(loops.is_empty(), "import loops in src/render: {loops:#?}");
}

#[test]
fn the_document_and_action_layers_know_no_egui() {
    for (module, file) in modules(&APP) {
        if layer(&APP, &module) < 2 {
            let text = code(&std::fs::read_to_string(&file).expect("source"));
            assert!(
                !text.contains("egui"),
                "{} uses egui: it belongs to a higher layer",
                file.display()
            );
        }
    }
}

#[test]
fn the_reader_resolves_what_a_file_names() {
    let children = BTreeSet::from(["gizmo".to_owned(), "grid".to_owned()]);
    let got = paths(
        "app",
        "viewport::panel",
        "use super::{camera_control, gizmo::Drag};\nuse crate::app::action::{Action, Editor};\n\
         // use crate::app::ui::Ui;\nlet s = \"crate::app::files\";\nstruct S { grid: u8 }",
        &children,
    );
    let modules: BTreeMap<String, PathBuf> = [
        "viewport",
        "viewport::camera_control",
        "viewport::gizmo",
        "viewport::grid",
        "action",
        "ui",
        "files",
    ]
    .iter()
    .map(|m| ((*m).to_owned(), PathBuf::new()))
    .collect();
    let targets: BTreeSet<String> = got.iter().filter_map(|p| target(p, &modules)).collect();
    assert_eq!(
        targets,
        BTreeSet::from([
            "viewport::camera_control".to_owned(),
            "viewport::gizmo".to_owned(),
            "action".to_owned()
        ])
    );
}
