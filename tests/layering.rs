//! The layering ARCHITECTURE.md draws is the code's: the imports among the
//! top-level modules of `src/` (read from every `crate::` path) are exactly the
//! graph written there, planning imports nothing from pipeline, export nothing
//! from commands, and no modules import each other in a circle.

mod common;

use std::collections::{BTreeMap, BTreeSet};

type Graph = BTreeMap<String, BTreeSet<String>>;

/// The module of `src/<rel>`: its first path component without `.rs`.
fn module_of(rel: &std::path::Path) -> String {
    let first = rel.components().next().unwrap().as_os_str().to_string_lossy().to_string();
    first.trim_end_matches(".rs").to_string()
}

fn rust_files(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// Identifiers that follow `crate::` (also inside `use crate::{a, b::c}` groups).
fn imported(text: &str) -> BTreeSet<String> {
    let code: String = text.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n");
    let ident = |s: &str| -> String { s.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect() };
    let mut out = BTreeSet::new();
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // The group up to its matching brace.
            let mut level = 1;
            let end = group
                .char_indices()
                .find(|&(_, c)| {
                    level += i32::from(c == '{') - i32::from(c == '}');
                    level == 0
                })
                .map_or(group.len(), |(k, _)| k);
            let body = &group[..end];
            // Top-level items of the group: the first identifier of each comma-separated entry at depth 0.
            let mut depth = 0;
            let mut start = true;
            for (k, c) in body.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    ',' if depth == 0 => start = true,
                    c if start && (c.is_ascii_alphabetic() || c == '_') => {
                        out.insert(ident(&body[k..]));
                        start = false;
                    }
                    _ => {}
                }
            }
        } else {
            out.insert(ident(rest));
        }
    }
    out
}

fn code_graph() -> Graph {
    let src = common::repo("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut g = Graph::new();
    for f in files {
        let m = module_of(f.strip_prefix(&src).unwrap());
        if m == "main" || m == "lib" {
            continue;
        }
        let uses = imported(&std::fs::read_to_string(&f).unwrap());
        let entry = g.entry(m.clone()).or_default();
        entry.extend(uses.into_iter().filter(|u| *u != m && !u.is_empty()));
    }
    g
}

/// The graph in ARCHITECTURE.md: lines `module -> a, b, c` in the block after "Imports".
fn documented_graph() -> Graph {
    let text = std::fs::read_to_string(common::repo("ARCHITECTURE.md")).unwrap();
    let block = text.split("module -> what it imports").nth(1).expect("the imports block of ARCHITECTURE.md");
    let block = block.split("```").nth(1).unwrap();
    let mut g = Graph::new();
    for line in block.lines().filter(|l| l.contains("->")) {
        let (m, deps) = line.split_once("->").unwrap();
        let deps = deps.split(',').map(|d| d.trim().to_string()).filter(|d| !d.is_empty() && d != "(nothing)");
        g.insert(m.trim().to_string(), deps.collect());
    }
    g
}

/// Modules on a circle of imports (Tarjan's strongly connected components of size > 1).
fn circles(g: &Graph) -> Vec<Vec<String>> {
    struct T<'a> {
        g: &'a Graph,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(t: &mut T<'a>, v: &'a str) {
        let n = t.index.len();
        t.index.insert(v, n);
        t.low.insert(v, n);
        t.stack.push(v);
        for w in t.g.get(v).into_iter().flatten() {
            let w = w.as_str();
            if !t.index.contains_key(w) {
                visit(t, w);
                let lw = t.low[w];
                t.low.insert(v, t.low[v].min(lw));
            } else if t.stack.contains(&w) {
                let iw = t.index[w];
                t.low.insert(v, t.low[v].min(iw));
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = t.stack.pop() {
                comp.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                t.out.push(comp);
            }
        }
    }
    let mut t = T { g, index: BTreeMap::new(), low: BTreeMap::new(), stack: Vec::new(), out: Vec::new() };
    for v in g.keys() {
        if !t.index.contains_key(v.as_str()) {
            visit(&mut t, v);
        }
    }
    t.out
}

#[test]
fn the_documented_layering_is_the_code_s() {
    let code = code_graph();
    assert!(code.len() > 10, "{} modules read", code.len());
    assert!(code["study"].contains("pipeline"), "the reader misses plain `use crate::` lines");
    assert_eq!(documented_graph(), code, "ARCHITECTURE.md's imports block differs from the code's imports");
    assert!(!code["planning"].contains("pipeline"), "planning imports pipeline");
    assert!(!code["export"].contains("commands"), "export imports commands");
    assert!(!code["export"].contains("study"), "export imports study");
    let thin: BTreeSet<String> = ["error", "study"].map(String::from).into();
    assert_eq!(code["commands"], thin, "commands are thin: they call a study and nothing else");
    assert_eq!(circles(&code), Vec::<Vec<String>>::new(), "modules that import each other in a circle");
}

/// The identifiers a path continues with after `prefix` (`a` in `a::x`, `a`
/// and `b` in `{a::x, b}`), for every place `prefix` occurs in `code`.
fn continuations(code: &str, prefix: &str) -> BTreeSet<String> {
    let ident = |s: &str| -> String { s.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect() };
    let mut out = BTreeSet::new();
    for (i, _) in code.match_indices(prefix) {
        let rest = &code[i + prefix.len()..];
        match rest.strip_prefix('{') {
            Some(group) => {
                let body = &group[..group.find('}').unwrap_or(group.len())];
                out.extend(body.split(',').map(|p| ident(p.trim())).filter(|p| !p.is_empty()));
            }
            None => {
                out.insert(ident(rest));
            }
        }
    }
    out
}

/// Files as nodes (`engine::world`), an arrow for every path that names
/// another file of the same folder or of another (`crate::a::b::..`,
/// `super::b::..`). Paths through a folder's `mod.rs` front name no file.
fn file_graph() -> Graph {
    let src = common::repo("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let is_file = |a: &str, b: &str| src.join(a).join(format!("{b}.rs")).is_file() && b != "mod";
    let mut g = Graph::new();
    for f in files {
        let rel = f.strip_prefix(&src).unwrap();
        let parts: Vec<String> = rel.iter().map(|c| c.to_string_lossy().trim_end_matches(".rs").to_string()).collect();
        if parts.len() != 2 || parts[1] == "mod" {
            continue;
        }
        let node = format!("{}::{}", parts[0], parts[1]);
        let text = std::fs::read_to_string(&f).unwrap();
        let code: String = text.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n");
        let mut to = BTreeSet::new();
        for a in continuations(&code, "crate::") {
            for b in continuations(&code, &format!("crate::{a}::")) {
                if is_file(&a, &b) {
                    to.insert(format!("{a}::{b}"));
                }
            }
        }
        for b in continuations(&code, "super::") {
            if is_file(&parts[0], &b) {
                to.insert(format!("{}::{b}", parts[0]));
            }
        }
        to.remove(&node);
        g.insert(node, to);
    }
    g
}

/// No two files import each other, directly or around a circle (within a
/// folder, e.g. `engine/fingers.rs` and `engine/world.rs`, or across folders).
#[test]
fn no_files_import_each_other_in_a_circle() {
    let g = file_graph();
    assert!(g.len() > 60, "{} files read", g.len());
    assert!(g["study::sweep"].contains("study::simulate"), "the reader misses `super::` paths");
    assert!(g["study::sweep"].contains("pipeline::sweep"), "the reader misses `crate::` paths to files");
    assert_eq!(circles(&g), Vec::<Vec<String>>::new(), "files that import each other in a circle");
}

/// The circle finder and the `use` reader on cases with known answers.
#[test]
fn the_checks_themselves_work() {
    let g: Graph = [("a", &["b"][..]), ("b", &["c"][..]), ("c", &["a"][..]), ("d", &["a"][..])]
        .iter()
        .map(|(k, v)| (k.to_string(), v.iter().map(|s| s.to_string()).collect()))
        .collect();
    let mut c = circles(&g);
    c[0].sort();
    assert_eq!(c, vec![vec!["a".to_string(), "b".into(), "c".into()]]);
    let uses = imported("use crate::{a::x, b::{c, d}, e};\nlet y = crate::f::g(); // crate::h\n");
    assert_eq!(uses, ["a", "b", "e", "f"].iter().map(|s| s.to_string()).collect());
}
