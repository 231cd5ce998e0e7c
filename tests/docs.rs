//! The documentation's links resolve: every relative link in README.md,
//! ARCHITECTURE.md and docs/*.md names an existing file, and every `#anchor`
//! a heading of that file (GitHub's slugs). The README stays a front page.

mod common;

use std::path::{Path, PathBuf};

use common::repo;

/// GitHub's heading anchor: lower case, punctuation dropped, spaces to hyphens.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

fn anchors(text: &str) -> Vec<String> {
    text.lines().filter(|l| l.starts_with('#')).map(|l| slug(l.trim_start_matches('#'))).collect()
}

/// `(target, line)` of every markdown link `[..](target)` outside code blocks.
fn links(text: &str) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    let mut code = false;
    for (n, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            code = !code;
            continue;
        }
        if code {
            continue;
        }
        let mut rest = line;
        while let Some(i) = rest.find("](") {
            let after = &rest[i + 2..];
            let Some(j) = after.find(')') else { break };
            out.push((after[..j].to_string(), n + 1));
            rest = &after[j..];
        }
    }
    out
}

fn documents() -> Vec<PathBuf> {
    let mut docs = vec![repo("README.md"), repo("ARCHITECTURE.md")];
    let mut pages: Vec<PathBuf> = std::fs::read_dir(repo("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    pages.sort();
    docs.extend(pages);
    docs
}

#[test]
fn every_relative_link_resolves() {
    let mut checked = 0;
    for doc in documents() {
        let text = std::fs::read_to_string(&doc).unwrap();
        let dir = doc.parent().unwrap_or(Path::new("."));
        for (target, line) in links(&text) {
            if target.starts_with("http://") || target.starts_with("https://") || target.starts_with("mailto:") {
                continue;
            }
            let (file, anchor) = target.split_once('#').map_or((target.as_str(), None), |(f, a)| (f, Some(a)));
            let path = if file.is_empty() { doc.clone() } else { dir.join(file) };
            assert!(path.exists(), "{}:{line}: link to {target}: {} does not exist", doc.display(), path.display());
            if let Some(a) = anchor {
                let headings = anchors(&std::fs::read_to_string(&path).unwrap());
                assert!(
                    headings.iter().any(|h| h == a),
                    "{}:{line}: no heading #{a} in {}",
                    doc.display(),
                    path.display()
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 30, "only {checked} links found: the parser is broken");
}

#[test]
fn readme_is_a_front_page() {
    let text = std::fs::read_to_string(repo("README.md")).unwrap();
    let n = text.lines().count();
    assert!(n <= 200, "README.md has {n} lines; the rest belongs in docs/");
    assert!(text.contains("cargo run --release -- sweep") && text.contains("cargo test --release --locked"));
    let ci = std::fs::read_to_string(repo(".ci/run")).unwrap();
    assert!(ci.lines().any(|l| l.trim() == "cargo test --release --locked"), ".ci/run runs the README's test command");
}

#[test]
fn every_subcommand_and_flag_is_documented() {
    let doc = std::fs::read_to_string(repo("docs/commands.md")).unwrap();
    let help = |args: &[&str]| {
        let o = common::bin().args(args).arg("--help").output().unwrap();
        String::from_utf8(o.stdout).unwrap()
    };
    let top = help(&[]);
    let commands: Vec<String> = top
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|c| c != "help")
        .collect();
    assert!(commands.len() >= 6, "{top}");
    for c in &commands {
        assert!(doc.contains(&format!("## `{c}`")), "docs/commands.md has no section for `{c}`");
        for flag in help(&[c]).split_whitespace().filter(|w| w.starts_with("--") && w.len() > 2) {
            let flag = flag.trim_end_matches(',');
            if flag == "--help" {
                continue;
            }
            assert!(doc.contains(flag), "docs/commands.md does not mention {c} {flag}");
        }
    }
}

/// Every file of the repository's tree that a clone holds (no `target/`,
/// `.git/` or ignored run outputs), sorted.
fn repository_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
        entries.sort();
        for path in entries {
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            if path.is_dir() {
                let skipped = ["target", ".git", "__pycache__", "node_modules"].contains(&name.as_str())
                    || path == repo("recordings/report")
                    || path.starts_with(repo("recordings/waypoints"));
                if !skipped {
                    walk(&path, out);
                }
            } else {
                let run_output = path.parent() == Some(&repo("recordings")) && name.ends_with(".mcap");
                if !(name.ends_with(".tmp") || run_output) {
                    out.push(path);
                }
            }
        }
    }
    let mut out = Vec::new();
    walk(&repo(""), &mut out);
    out
}

/// The repository stands alone: no file in it names the folder that sits
/// beside the clone on the developers' machines (a user's clone has none).
#[test]
fn no_file_names_a_folder_outside_the_repository() {
    let outside = concat!("..", "/shared");
    let files = repository_files();
    assert!(files.len() > 100, "only {} files found: the walk is broken", files.len());
    let mut hits = Vec::new();
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        if bytes.windows(outside.len()).any(|w| w == outside.as_bytes()) {
            hits.push(path.strip_prefix(repo("")).unwrap().display().to_string());
        }
    }
    assert!(hits.is_empty(), "files naming {outside}: {hits:?}");
}

/// Every path literal the tests hand to `repo(..)` or name under
/// `tests/fixtures/` exists inside the repository: no test reads a file
/// beside the clone.
#[test]
fn every_path_a_test_names_is_in_the_repository() {
    let mut checked = 0;
    for path in repository_files()
        .into_iter()
        .filter(|p| p.starts_with(repo("tests")) && p.extension().is_some_and(|e| e == "rs"))
    {
        let text = std::fs::read_to_string(&path).unwrap();
        for (n, line) in text.lines().enumerate() {
            let mut rest = line;
            while let Some(i) = rest.find('"') {
                let after = &rest[i + 1..];
                let Some(j) = after.find('"') else { break };
                let literal = &after[..j];
                rest = &after[j + 1..];
                let named = ["tests/", "urdf/", "scenes/", "tasks/", "examples/", "assets/"]
                    .iter()
                    .any(|p| literal.starts_with(p));
                // A name with `no_such` is a test's deliberately missing file.
                if !named || literal.contains('{') || literal.ends_with('/') || literal.contains("no_such") {
                    continue;
                }
                // `FILE:IDS` (a `--grasps` selection) names FILE.
                let literal = match literal.rsplit_once(':') {
                    Some((file, _)) if file.ends_with(".csv") || file.ends_with(".json") => file,
                    _ => literal,
                };
                assert!(!literal.contains(".."), "{}:{}: {literal} leaves the repository", path.display(), n + 1);
                assert!(repo(literal).exists(), "{}:{}: {literal} does not exist", path.display(), n + 1);
                checked += 1;
            }
        }
    }
    assert!(checked > 20, "only {checked} path literals found: the scan is broken");
}

/// The commands a user can paste from the README and docs/ name files that a
/// fresh clone has: every argument of an input flag (`--scene`, `--task`,
/// `--urdf`, `--input`, `--grasps FILE`, `--claims`) that is a concrete path,
/// not a placeholder such as `S`, `FILE.csv` or `ROBOT.urdf`.
#[test]
fn every_path_a_documented_command_names_exists() {
    const INPUT_FLAGS: [&str; 7] = ["--scene", "--task", "--urdf", "--input", "--grasps", "--claims", "--checks"];
    let placeholder = |w: &str| {
        w.is_empty()
            || w.contains(['[', ']', '|', '<', '>'])
            || w.contains("...")
            || w.chars().next().is_some_and(|c| c.is_ascii_uppercase())
            || !(w.contains('/')
                || w.ends_with(".toml")
                || w.ends_with(".urdf")
                || w.ends_with(".csv")
                || w.ends_with(".json"))
    };
    let mut checked = 0;
    for doc in documents() {
        let text = std::fs::read_to_string(&doc).unwrap();
        let mut code = false;
        let mut command: Option<String> = None;
        let mut commands = Vec::new();
        for (n, line) in text.lines().enumerate() {
            if line.trim_start().starts_with("```") {
                code = !code;
                continue;
            }
            if !code {
                continue;
            }
            let body = line.split(" # ").next().unwrap_or("").trim().trim_start_matches("$ ");
            if let Some(c) = command.as_mut() {
                c.push(' ');
                c.push_str(body.trim_end_matches('\\'));
            } else if body.starts_with("cargo run") || body.starts_with("postgrasp ") {
                command = Some(format!("{}:{} {}", doc.display(), n + 1, body.trim_end_matches('\\')));
            }
            if !body.ends_with('\\') {
                commands.extend(command.take());
            }
        }
        for c in commands {
            let (place, words) = c.split_once(' ').unwrap();
            let words: Vec<&str> = words.split_whitespace().collect();
            for pair in words.windows(2) {
                if !INPUT_FLAGS.contains(&pair[0]) {
                    continue;
                }
                let arg = pair[1].trim_matches(['\'', '"']);
                let file = arg.split(':').next().unwrap_or(arg);
                if placeholder(file) {
                    continue;
                }
                assert!(repo(file).exists(), "{place}: `{} {arg}`: {file} is not in the repository", pair[0]);
                checked += 1;
            }
        }
    }
    assert!(checked >= 8, "only {checked} paths found in documented commands: the parser is broken");
}
