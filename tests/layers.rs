//! The layers import only downward (docs/architecture.md): a change goes in the layer it is
//! about, and nothing below knows the layers above it. Read from the sources themselves.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

type Module = Vec<String>;

/// The diagnosis's layers, lowest first; the pipeline (`diagnose` itself) sits above the
/// decision and below the output, which only writes what the pipeline concluded.
const DIAGNOSIS_LAYERS: [&str; 5] = ["evidence", "search", "decision", "", "output"];

/// Modules that never import the diagnosis: what it stands on, and the emulator beside it.
const BELOW_DIAGNOSIS: [&str; 7] = [
    "model",
    "solver",
    "simulator",
    "recording",
    "effects",
    "units",
    "emulator",
];

fn module_of(path: &Path) -> Module {
    let rel = path.strip_prefix("src").unwrap().with_extension("");
    let mut m: Module = rel
        .iter()
        .map(|s| s.to_string_lossy().into_owned())
        .collect();
    if m.last().is_some_and(|s| s == "mod" || s == "lib") {
        m.pop();
    }
    m
}

fn sources(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() && !p.ends_with("bin") {
            sources(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The source without comments and without its unit tests (which may reach anywhere).
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap_or("");
    text.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

fn path_at(s: &str) -> usize {
    s.find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
        .unwrap_or(s.len())
}

/// Every path a source names from `starts` (as `crate::a::b` or `super::c`), with a brace
/// group `p::{a, b::c}` expanded to `p::a`, `p::b::c`.
fn paths(code: &str, starts: &[String]) -> Vec<String> {
    let mut out = vec![];
    for start in starts {
        let pat = format!("{start}::");
        let mut from = 0;
        while let Some(i) = code[from..].find(&pat) {
            let at = from + i;
            from = at + pat.len();
            let before = code[..at].chars().last().unwrap_or(' ');
            if before.is_alphanumeric() || before == '_' || before == ':' {
                continue;
            }
            expand(&code[at..], String::new(), &mut out);
        }
    }
    out
}

fn expand(s: &str, prefix: String, out: &mut Vec<String>) {
    let n = path_at(s);
    let head = format!("{prefix}{}", &s[..n]);
    let rest = &s[n..];
    if !rest.starts_with('{') {
        out.push(head.trim_end_matches(':').to_string());
        return;
    }
    let (mut depth, mut item_start) = (0, 1);
    for (i, c) in rest.char_indices() {
        match c {
            '{' => depth += 1,
            '}' | ',' if depth == 1 => {
                let item = rest[item_start..i].trim_start();
                if !item.is_empty() && item != "self" {
                    expand(item, head.clone(), out);
                } else if item == "self" {
                    out.push(head.trim_end_matches(':').to_string());
                }
                item_start = i + 1;
                if c == '}' {
                    return;
                }
            }
            '}' => depth -= 1,
            _ => {}
        }
    }
}

/// The module a path names: the longest known module it starts with, seen from `from`.
fn resolve(path: &str, from: &Module, modules: &BTreeSet<Module>) -> Option<Module> {
    let mut segs: Vec<&str> = path.split("::").collect();
    let mut base: Module = match segs.first() {
        Some(&"crate") => {
            segs.remove(0);
            vec![]
        }
        Some(&"super") => {
            let mut b = from.clone();
            while segs.first() == Some(&"super") {
                segs.remove(0);
                b.pop();
            }
            b
        }
        _ => from.clone(),
    };
    base.extend(segs.iter().map(|s| s.to_string()));
    (1..=base.len())
        .rev()
        .map(|k| base[..k].to_vec())
        .find(|m| modules.contains(m))
}

fn imports() -> BTreeMap<Module, BTreeSet<Module>> {
    let mut files = vec![];
    sources(Path::new("src"), &mut files);
    let modules: BTreeSet<Module> = files.iter().map(|f| module_of(f)).collect();
    let mut graph = BTreeMap::new();
    for f in &files {
        let me = module_of(f);
        let text = code(&std::fs::read_to_string(f).unwrap());
        // A module file reaches its children by their bare names as well.
        let mut starts = vec!["crate".to_string(), "super".to_string()];
        starts.extend(
            modules
                .iter()
                .filter(|m| m.len() == me.len() + 1 && m.starts_with(&me))
                .map(|m| m[me.len()].clone()),
        );
        let used: BTreeSet<Module> = paths(&text, &starts)
            .iter()
            .filter_map(|p| resolve(p, &me, &modules))
            .filter(|m| *m != me && !m.is_empty())
            .collect();
        graph.insert(me, used);
    }
    graph
}

fn diagnosis_rank(m: &Module) -> Option<usize> {
    if top(m) != "diagnose" {
        return None;
    }
    let layer = m.get(1).map(String::as_str).unwrap_or("");
    let layer = if DIAGNOSIS_LAYERS.contains(&layer) {
        layer
    } else {
        ""
    };
    DIAGNOSIS_LAYERS.iter().position(|l| *l == layer)
}

/// The crate-level module `m` belongs to ("" for the crate root).
fn top(m: &Module) -> &str {
    m.first().map(String::as_str).unwrap_or("")
}

fn name(m: &Module) -> String {
    m.join("::")
}

#[test]
fn the_diagnosis_layers_import_only_downward() {
    let graph = imports();
    assert!(graph.len() > 40, "the sources were not found: {graph:?}");
    let mut upward = vec![];
    for (m, used) in &graph {
        for u in used {
            let up = match (diagnosis_rank(m), diagnosis_rank(u)) {
                (Some(a), Some(b)) => b > a,
                (None, Some(_)) => BELOW_DIAGNOSIS.contains(&top(m)),
                _ => false,
            };
            if up {
                upward.push(format!("{} -> {}", name(m), name(u)));
            }
        }
    }
    assert!(upward.is_empty(), "imports upward: {upward:#?}");
}

#[test]
fn the_recording_and_the_vocabulary_stand_below_the_emulator_and_the_diagnosis() {
    let graph = imports();
    let above = ["diagnose", "emulator", "envelope", "fmi"];
    let mut wrong = vec![];
    for (m, used) in &graph {
        if ["recording", "effects", "units"].contains(&top(m)) {
            for u in used.iter().filter(|u| above.contains(&top(u))) {
                wrong.push(format!("{} -> {}", name(m), name(u)));
            }
        }
    }
    assert!(wrong.is_empty(), "imports upward: {wrong:#?}");
    let emulator_uses: BTreeSet<String> = graph
        .iter()
        .filter(|(m, _)| top(m) == "emulator")
        .flat_map(|(_, u)| u.iter().map(|m| top(m).to_string()))
        .collect();
    assert!(
        emulator_uses.contains("recording"),
        "the emulator writes recordings through the recording format: {emulator_uses:?}"
    );
}

/// A cycle among the modules of one part, found by depth-first search.
fn cycle(graph: &BTreeMap<Module, BTreeSet<Module>>, part: &str) -> Option<Vec<String>> {
    fn visit(
        m: &Module,
        graph: &BTreeMap<Module, BTreeSet<Module>>,
        part: &str,
        stack: &mut Vec<Module>,
        done: &mut BTreeSet<Module>,
    ) -> Option<Vec<String>> {
        if let Some(i) = stack.iter().position(|s| s == m) {
            return Some(stack[i..].iter().chain([m]).map(name).collect());
        }
        if !done.insert(m.clone()) {
            return None;
        }
        stack.push(m.clone());
        for u in graph
            .get(m)
            .into_iter()
            .flatten()
            .filter(|u| top(u) == part)
        {
            if let Some(c) = visit(u, graph, part, stack, done) {
                return Some(c);
            }
        }
        stack.pop();
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .filter(|m| top(m) == part)
        .find_map(|m| visit(m, graph, part, &mut vec![], &mut done))
}

#[test]
fn no_import_circle_in_the_diagnosis_or_the_recording() {
    let graph = imports();
    for part in ["diagnose", "recording"] {
        assert_eq!(cycle(&graph, part), None, "an import circle in {part}");
    }
}

#[test]
fn the_reader_sees_an_upward_import_and_a_circle() {
    let modules: BTreeSet<Module> = [
        vec!["diagnose"],
        vec!["diagnose", "output"],
        vec!["diagnose", "output", "html"],
        vec!["diagnose", "evidence"],
        vec!["diagnose", "evidence", "fit"],
    ]
    .into_iter()
    .map(|m| m.into_iter().map(String::from).collect())
    .collect();
    let fit: Module = vec!["diagnose".into(), "evidence".into(), "fit".into()];
    let code = "use crate::diagnose::output::{html::{self, page}, x};\nlet a = super::fit::Fitted;";
    let found: BTreeSet<Module> = paths(code, &["crate".into(), "super".into()])
        .iter()
        .filter_map(|p| resolve(p, &fit, &modules))
        .collect();
    let html: Module = vec!["diagnose".into(), "output".into(), "html".into()];
    assert!(found.contains(&html), "{found:?}");
    assert!(diagnosis_rank(&html) > diagnosis_rank(&fit));
    let mut g = BTreeMap::new();
    g.insert(fit.clone(), BTreeSet::from([html.clone()]));
    g.insert(html.clone(), BTreeSet::from([fit.clone()]));
    assert!(cycle(&g, "diagnose").is_some());
}
