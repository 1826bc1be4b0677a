//! The editor's layers, read from its source: every file of `src/app/` uses only its own
//! layer and those below it (document < action < viewport < files < ui < `app/mod.rs`), no
//! files of `src/app/` import each other in a loop, and the two lowest layers know no egui.
//!
//! A file's imports are the paths it names outside comments: `crate::app::…`, `super::…`,
//! `self::…` and its own submodules, each resolved to the file that defines what the path
//! reaches (a module's file, or the file of the module an item is taken from).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers from the bottom up; `app/mod.rs` wires them all.
const LAYERS: [&str; 5] = ["document", "action", "viewport", "files", "ui"];

/// A module path below `app` ("viewport::gizmo"; "" is `app` itself) and its file.
fn modules() -> BTreeMap<String, PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/app");
    let mut out = BTreeMap::new();
    let mut stack = vec![root.clone()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("src/app") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path.strip_prefix(&root).expect("below src/app");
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

/// The paths a file names, each as segments from `app` ("viewport", "gizmo", "Drag"), with
/// `use` groups (`{a, b::c}`) expanded one level.
fn paths(module: &str, text: &str, children: &BTreeSet<String>) -> Vec<Vec<String>> {
    let here: Vec<String> = module
        .split("::")
        .filter(|s| !s.is_empty())
        .map(str::to_owned)
        .collect();
    // A mod.rs file is its folder's module, so `super` from it is the folder's parent; an
    // inline `mod` is not followed (name its paths from `crate::app` instead).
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
        if !rooted || bytes.get(j) != Some(&':') {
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
                if rest.next().map(String::as_str) != Some("app") {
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

/// The layer of a module: its place in [`LAYERS`], or past them for `app/mod.rs`.
fn layer(module: &str) -> usize {
    let top = module.split("::").next().unwrap_or_default();
    LAYERS
        .iter()
        .position(|l| *l == top)
        .unwrap_or(LAYERS.len())
}

/// Every import between files of `src/app/`: (from, to).
fn imports() -> BTreeSet<(String, String)> {
    let modules = modules();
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
        for p in paths(module, &text, &children) {
            if let Some(t) = target(&p, &modules)
                && &t != module
            {
                edges.insert((module.clone(), t));
            }
        }
    }
    edges
}

#[test]
fn no_layer_uses_one_above_it() {
    let edges = imports();
    assert!(
        edges.len() > 40,
        "the reader found only {} imports: {edges:?}",
        edges.len()
    );
    let upward: Vec<_> = edges
        .iter()
        .filter(|(from, to)| layer(to) > layer(from))
        .collect();
    assert!(
        upward.is_empty(),
        "imports from a lower layer up: {upward:#?}"
    );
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

#[test]
fn no_files_of_the_editor_import_each_other_in_a_loop() {
    let edges = imports();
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
    assert!(loops.is_empty(), "import loops in src/app: {loops:#?}");
}

#[test]
fn the_document_and_action_layers_know_no_egui() {
    for (module, file) in modules() {
        if layer(&module) < 2 {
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
    let children = BTreeSet::from(["gizmo".to_owned()]);
    let got = paths(
        "viewport::panel",
        "use super::{camera_control, gizmo::Drag};\nuse crate::app::action::{Action, Editor};\n\
         // use crate::app::ui::Ui;\nlet s = \"crate::app::files\";",
        &children,
    );
    let modules: BTreeMap<String, PathBuf> = [
        "viewport",
        "viewport::camera_control",
        "viewport::gizmo",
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
