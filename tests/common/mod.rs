//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use nalgebra::{DMatrix, Vector3};
use postgrasp::model::{Chain, ChainOptions, RobotTree};
use proptest::prelude::*;

pub fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// The paper's scene from `scenes/paper.toml`, its robot loaded; `gravity` overrides the scene's.
pub fn paper_setup(gravity: Option<bool>) -> postgrasp::pipeline::Setup {
    let scene = postgrasp::planning::Scene::from_file(&repo("scenes/paper.toml")).expect("paper scene");
    postgrasp::pipeline::Setup::new(scene, gravity).expect("paper setup")
}

/// The paper's three tasks from `tasks/`.
pub fn paper_tasks() -> Vec<postgrasp::planning::Task> {
    (1..=3).map(|i| postgrasp::planning::Task::from_file(&repo(&format!("tasks/task{i}.toml"))).unwrap()).collect()
}

/// One bad-input case of `tests/corpus/<dir>/`: its path, text and the message
/// fragments its first line expects (`expect: a | b`, in any comment syntax).
pub struct CorpusCase {
    pub path: PathBuf,
    pub text: String,
    pub expect: Vec<String>,
}

/// Every case of `tests/corpus/<dir>/`, sorted by file name.
pub fn corpus(dir: &str) -> Vec<CorpusCase> {
    let mut entries: Vec<PathBuf> =
        std::fs::read_dir(repo(&format!("tests/corpus/{dir}"))).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    let cases: Vec<CorpusCase> = entries
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap();
            let first = text.lines().next().unwrap_or("");
            let spec =
                first.split("expect:").nth(1).unwrap_or_else(|| panic!("{} lacks an expect: line", path.display()));
            let spec = spec.trim_end_matches("-->").trim_end_matches('#').trim();
            let expect = spec.split('|').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect();
            CorpusCase { path, text, expect }
        })
        .collect();
    assert!(!cases.is_empty(), "tests/corpus/{dir} is empty");
    cases
}

/// Rethink's URDF as published, shipped in tests/fixtures/reference/.
pub fn reference_urdf() -> PathBuf {
    repo("tests/fixtures/reference/baxter_description/urdf/baxter.urdf")
}

pub fn project_tree() -> RobotTree {
    RobotTree::from_file(repo("urdf/baxter.urdf")).expect("project URDF loads")
}

pub fn reference_tree() -> RobotTree {
    RobotTree::from_file(reference_urdf()).expect("reference URDF loads")
}

pub fn arm_chain(tree: &RobotTree, side: &str) -> Chain {
    Chain::new(tree, "base", &format!("{side}_gripper"), &ChainOptions::default()).expect("arm chain")
}

/// Max |a - b| / max(1, |b|) over all entries.
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs() / y.abs().max(1.0)).fold(0.0, f64::max)
}

pub fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0, |acc, x| acc.max(x.abs()))
}

/// A state (q within the limits, v, a) for a 7-joint Baxter arm.
pub fn baxter_state() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    let chain = arm_chain(&project_tree(), "left");
    let q: Vec<_> = chain.bodies.iter().map(|b| b.limit.lower..b.limit.upper).collect();
    (q, prop::collection::vec(-2.0..2.0f64, 7), prop::collection::vec(-5.0..5.0f64, 7))
}

pub fn vec3(v: &[f64]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

/// A JSON number, array of numbers, or array of rows, flattened row-major.
pub fn json_f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .flat_map(|x| match x {
            serde_json::Value::Array(row) => row.iter().map(|y| y.as_f64().unwrap()).collect::<Vec<_>>(),
            other => vec![other.as_f64().unwrap()],
        })
        .collect()
}

/// The real `postgrasp` binary, run from the repository root.
pub fn bin() -> assert_cmd::Command {
    let mut c = assert_cmd::Command::cargo_bin("postgrasp").unwrap();
    c.current_dir(repo("."));
    c
}

const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

/// Check an MCAP file end to end: both magic markers, the record structure, the
/// data-section CRC (in `DataEnd`, over every byte before it) and the summary
/// CRC (in the footer, over the summary section and the footer's offsets), then
/// decode every record and message (chunk CRCs, decompression). Any changed
/// byte fails one of these. The error says which check and where.
pub fn validate_mcap(bytes: &[u8]) -> Result<(), String> {
    let n = bytes.len();
    if n < 2 * MAGIC.len() || &bytes[..8] != MAGIC || &bytes[n - 8..] != MAGIC {
        return Err("missing MCAP magic at the start or end".into());
    }
    let read_u64 = |at: usize| -> Result<u64, String> {
        bytes
            .get(at..at + 8)
            .map(|b| u64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
            .ok_or_else(|| format!("truncated at byte {at}"))
    };
    let mut at = 8;
    let mut footer = None;
    while at < n - 8 {
        let opcode = bytes[at];
        let len = usize::try_from(read_u64(at + 1)?).map_err(|_| format!("record length overflows at byte {at}"))?;
        let body = at + 9;
        let end = body
            .checked_add(len)
            .filter(|&e| e <= n - 8)
            .ok_or_else(|| format!("record at byte {at} (opcode {opcode:#04x}) runs past the end"))?;
        match opcode {
            0x0F => {
                let stored = u32::from_le_bytes(
                    bytes.get(body..body + 4).and_then(|b| b.try_into().ok()).ok_or("truncated DataEnd")?,
                );
                let computed = crc32fast::hash(&bytes[..at]);
                if stored != 0 && stored != computed {
                    return Err(format!(
                        "data section CRC mismatch (stored {stored:#010x}, computed {computed:#010x})"
                    ));
                }
            }
            0x02 => footer = Some((at, body)),
            _ => {}
        }
        at = end;
    }
    if at != n - 8 {
        return Err(format!("records end at byte {at}, not at the trailing magic (byte {})", n - 8));
    }
    let (footer_at, body) = footer.ok_or("no footer record")?;
    let summary_start = usize::try_from(read_u64(body)?).map_err(|_| "bad summary offset")?;
    let stored =
        u32::from_le_bytes(bytes.get(body + 16..body + 20).and_then(|b| b.try_into().ok()).ok_or("truncated footer")?);
    if stored != 0 {
        let from = if summary_start == 0 { footer_at } else { summary_start };
        let computed = crc32fast::hash(bytes.get(from..body + 16).ok_or("summary offset out of range")?);
        if stored != computed {
            return Err(format!("summary CRC mismatch (stored {stored:#010x}, computed {computed:#010x})"));
        }
    }
    for r in mcap::read::LinearReader::new(bytes).map_err(|e| e.to_string())? {
        r.map_err(|e| e.to_string())?;
    }
    for m in mcap::MessageStream::new(bytes).map_err(|e| e.to_string())? {
        m.map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// Names of the files in `dir` (not below it) that end in `.tmp`.
pub fn tmp_files(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

/// Every file under `dir` (recursively), by its path relative to `dir`, with its bytes.
pub fn files_under(dir: &std::path::Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.insert(p.strip_prefix(dir).unwrap().display().to_string(), std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// `scenes/<name>` rewritten into `dir`: its URDF path (or `urdf`) and a mesh object's file absolute, `edit` applied.
pub fn rewritten_scene(
    dir: &std::path::Path,
    name: &str,
    urdf: Option<&std::path::Path>,
    edit: impl Fn(String) -> String,
) -> PathBuf {
    let text = std::fs::read_to_string(repo(&format!("scenes/{name}"))).unwrap();
    let text: Vec<String> = text
        .lines()
        .map(|l| match (l.strip_prefix("urdf = \"../"), l.strip_prefix("mesh = \"")) {
            (Some(rest), _) => {
                let default = repo(rest.split('"').next().unwrap());
                format!("urdf = {:?}", urdf.unwrap_or(&default).display().to_string())
            }
            // A mesh object's file, relative to scenes/.
            (_, Some(rest)) => {
                format!("mesh = {:?}", repo("scenes").join(rest.split('"').next().unwrap()).display().to_string())
            }
            _ => l.to_string(),
        })
        .collect();
    let out = dir.join(format!("{}_{name}", dir.read_dir().unwrap().count()));
    std::fs::write(&out, edit(text.join("\n") + "\n")).unwrap();
    out
}

/// `tests/fixtures/xarm7.toml` (the xArm7 of example-robot-data, unedited: a
/// 0.8 kg box, 30 N per finger, μ = 0.5, the TCP given as `tool_offset`, the
/// fingers 0.05 kg each, no hand mass) with its URDF at `urdf`, written into `dir`.
pub fn xarm7_scene(dir: &std::path::Path, urdf: &std::path::Path) -> PathBuf {
    let text = std::fs::read_to_string(repo("tests/fixtures/xarm7.toml")).unwrap();
    let from = "urdf = \"reference/xarm_description/urdf/xarm7.urdf\"";
    assert!(text.contains(from));
    let path = dir.join("xarm7.toml");
    std::fs::write(&path, text.replace(from, &format!("urdf = {:?}", urdf.display().to_string()))).unwrap();
    path
}
