//! Work split over a cluster's job array: `--shard K/N` runs the K-th of N
//! deterministic slices of a command's work units (unit i belongs to shard
//! `i mod N + 1`), and writes the units' raw results to
//! `<out>/shards/<command>_K_of_N.bin`; `postgrasp merge` checks that a set of
//! shard files is one complete, consistent split and hands the results, in
//! unit order, to the same code that writes the single-machine outputs.
//!
//! A shard file is CBOR (ciborium; self-describing, f64 exact) of a [`ShardFile`]: the
//! format and postgrasp version, the command and its request as given, a
//! digest of every input file's text, the shard, the total unit count and the
//! results. Raw results are never normalised: normalising by the maximum over
//! grasps happens once, at merge.
//!
//! CBOR has no checksum of its own, so the file is the CBOR payload followed by
//! [`TRAILER`] and the payload's SHA-256 (32 bytes); `merge` verifies it before
//! anything is decoded, so a truncated, bit-flipped or edited shard is refused.

use std::path::{Path, PathBuf};

use serde::{de::DeserializeOwned, Deserialize, Serialize};

use crate::error::{BadInput, Failure, StudyResult};

/// The K-th of N slices (K from 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// Which slice, 1..=n.
    pub k: usize,
    /// How many.
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let (k, n) = s.split_once('/').ok_or_else(|| format!("'{s}': expected K/N, e.g. 3/8"))?;
        let parse = |x: &str| x.trim().parse::<usize>().map_err(|_| format!("'{s}': '{x}' is not a whole number"));
        let (k, n) = (parse(k)?, parse(n)?);
        if n == 0 || k == 0 || k > n {
            return Err(format!("'{s}': need 1 <= K <= N (K counts from 1; a 0-based array index is K - 1)"));
        }
        if n > 100_000 {
            return Err(format!("'{s}': at most 100000 shards"));
        }
        Ok(Shard { k, n })
    }
}

impl Shard {
    /// Whether unit `i` (0-based) is this shard's.
    #[must_use]
    pub fn owns(&self, i: usize) -> bool {
        i % self.n == self.k - 1
    }

    /// This shard's units among `count`.
    #[must_use]
    pub fn select(&self, count: usize) -> Vec<usize> {
        (0..count).filter(|&i| self.owns(i)).collect()
    }

    /// The shard file's name for `command`.
    #[must_use]
    pub fn file_name(&self, command: &str) -> String {
        format!("{command}_{}_of_{}.bin", self.k, self.n)
    }
}

/// The format tag of shard files (2: a SHA-256 trailer, the URDF among the
/// inputs, a sweep's per-run files listed with their digests; 3: a sweep's
/// grasps as a `--grasps` selection, any set, not numbers of the scene's; 4:
/// every request holds its scene, tasks and grasps as one
/// [`crate::study::RunSet`]).
pub const FORMAT: &str = "postgrasp shard 4";

/// The bytes between a shard file's payload and its SHA-256.
pub const TRAILER: &[u8; 8] = b"PGSHA256";

/// SHA-256 of some bytes, as lower-case hex.
#[must_use]
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// A shard file's payload after its SHA-256 trailer is verified.
pub fn read_verified(path: &Path) -> Result<Vec<u8>, BadInput> {
    use sha2::Digest;
    crate::input::check_input_file(path, u64::MAX, true)?;
    let mut bytes = std::fs::read(path).map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
    let n = bytes.len();
    let ok = n >= TRAILER.len() + 32 && &bytes[n - 32 - TRAILER.len()..n - 32] == TRAILER && {
        let payload = &bytes[..n - 32 - TRAILER.len()];
        sha2::Sha256::digest(payload)[..] == bytes[n - 32..]
    };
    if !ok {
        return Err(BadInput(format!(
            "{}: corrupted, truncated or not a postgrasp shard file (its SHA-256 trailer does not match its contents)",
            path.display()
        )));
    }
    bytes.truncate(n - 32 - TRAILER.len());
    Ok(bytes)
}

/// One shard's file.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ShardFile<R> {
    /// [`FORMAT`].
    pub format: String,
    /// The postgrasp version that wrote it.
    pub version: String,
    /// `robust`, `pareto` or `sweep`.
    pub command: String,
    /// The command's request (CBOR), identical in every shard of a split.
    pub request: Vec<u8>,
    /// The input files and the FNV-1a digest of each one's text.
    pub inputs: Vec<(String, u64)>,
    /// Which slice.
    pub shard: Shard,
    /// The total number of units.
    pub units: usize,
    /// This shard's results, each with its unit index.
    pub results: Vec<(usize, R)>,
}

/// The digests of input texts, named as given.
#[must_use]
pub fn input_digests(inputs: &[(String, &str)]) -> Vec<(String, u64)> {
    inputs.iter().map(|(n, t)| (n.clone(), crate::input::digest(t.as_bytes()))).collect()
}

/// Write a shard file into `<out>/shards/`; returns its path.
pub fn write_shard<R: Serialize>(out: &Path, file: &ShardFile<R>) -> StudyResult<PathBuf> {
    let dir = out.join("shards");
    std::fs::create_dir_all(&dir).map_err(|e| BadInput(format!("cannot create {}: {e}", dir.display())))?;
    let path = dir.join(file.shard.file_name(&file.command));
    let mut bytes = Vec::new();
    ciborium::into_writer(file, &mut bytes)
        .map_err(|e| Failure::Internal(format!("encoding {}: {e}", path.display())))?;
    let digest = {
        use sha2::Digest;
        sha2::Sha256::digest(&bytes)
    };
    bytes.extend_from_slice(TRAILER);
    bytes.extend_from_slice(&digest);
    crate::output::write_bytes(&path, &bytes)?;
    Ok(path)
}

/// Write the shard file of `command`'s slice `shard` (`units` in all) into `<out>/shards/`.
pub fn save<Q: Serialize, R: Serialize>(
    out: &Path,
    command: &str,
    request: &Q,
    inputs: Vec<(String, u64)>,
    shard: Shard,
    units: usize,
    results: Vec<(usize, R)>,
) -> StudyResult<PathBuf> {
    let file = ShardFile {
        format: FORMAT.into(),
        version: env!("CARGO_PKG_VERSION").into(),
        command: command.into(),
        request: encode(request)?,
        inputs,
        shard,
        units,
        results,
    };
    write_shard(out, &file)
}

/// The command a shard file is for, without decoding its results.
pub fn command_of(path: &Path) -> StudyResult<String> {
    #[derive(Deserialize)]
    struct Head {
        format: String,
        version: String,
        command: String,
    }
    let bytes = read_verified(path)?;
    let h: Head = ciborium::from_reader(&bytes[..])
        .map_err(|e| BadInput(format!("{}: not a postgrasp shard file ({e})", path.display())))?;
    if h.format != FORMAT {
        return Err(BadInput(format!("{}: not a postgrasp shard file (format '{}')", path.display(), h.format)).into());
    }
    if h.version != env!("CARGO_PKG_VERSION") {
        return Err(BadInput(format!(
            "{}: written by postgrasp {}, this is {}: merge with the version that wrote it",
            path.display(),
            h.version,
            env!("CARGO_PKG_VERSION")
        ))
        .into());
    }
    Ok(h.command)
}

/// Every shard file of the given paths (a file, or a directory whose `shards/`
/// or itself holds `*.bin` files), sorted by path. A file reached twice (the
/// same argument twice, or a directory and a file in it) is refused: a merge
/// names each shard once.
pub fn shard_paths(paths: &[PathBuf]) -> StudyResult<Vec<PathBuf>> {
    let mut out: Vec<(PathBuf, PathBuf)> = Vec::new();
    for p in paths {
        if p.is_file() {
            out.push((p.clone(), p.clone()));
            continue;
        }
        let dir = if p.join("shards").is_dir() { p.join("shards") } else { p.clone() };
        let entries = std::fs::read_dir(&dir).map_err(|e| BadInput(format!("{}: cannot read: {e}", dir.display())))?;
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|f| f.extension().is_some_and(|x| x == "bin"))
            .collect();
        if found.is_empty() {
            return Err(BadInput(format!("{}: no shard files (*.bin) there", dir.display())).into());
        }
        out.extend(found.drain(..).map(|f| (f, p.clone())));
    }
    let mut seen: std::collections::BTreeMap<PathBuf, &Path> = std::collections::BTreeMap::new();
    for (file, via) in &out {
        let key = std::fs::canonicalize(file).unwrap_or_else(|_| file.clone());
        if let Some(first) = seen.insert(key, via) {
            return Err(BadInput(format!(
                "{} is named twice (through {} and {}): name each shard once",
                file.display(),
                first.display(),
                via.display()
            ))
            .into());
        }
    }
    let mut files: Vec<PathBuf> = out.into_iter().map(|(f, _)| f).collect();
    files.sort();
    Ok(files)
}

/// A complete split read back: the request, the input digests and every unit's
/// result in unit order.
pub struct Merged<R> {
    /// The request every shard was run with.
    pub request: Vec<u8>,
    /// The inputs' digests.
    pub inputs: Vec<(String, u64)>,
    /// The results, unit 0 first.
    pub results: Vec<R>,
    /// The shard file each unit's result came from.
    pub sources: Vec<PathBuf>,
}

/// Read the shard files of one command and check that they are one split: same
/// version, request and inputs, the same N, each K once, every unit once.
pub fn read_split<R: DeserializeOwned>(paths: &[PathBuf]) -> StudyResult<Merged<R>> {
    let mut files: Vec<(PathBuf, ShardFile<R>)> = Vec::with_capacity(paths.len());
    for p in paths {
        let bytes = read_verified(p)?;
        let f: ShardFile<R> = ciborium::from_reader(&bytes[..])
            .map_err(|e| BadInput(format!("{}: not a readable shard file ({e})", p.display())))?;
        files.push((p.clone(), f));
    }
    let (first_path, first) = &files[0];
    let n = first.shard.n;
    for (p, f) in &files[1..] {
        let differs = |what: &str| {
            BadInput(format!(
                "{} and {} are not shards of one run: their {what} differ",
                first_path.display(),
                p.display()
            ))
        };
        if f.command != first.command {
            return Err(differs("commands").into());
        }
        if f.request != first.request {
            return Err(differs("options").into());
        }
        if f.inputs != first.inputs {
            let which = f
                .inputs
                .iter()
                .zip(&first.inputs)
                .find(|(a, b)| a != b)
                .map_or_else(|| "input files".to_string(), |(a, _)| format!("input files ({} differs)", a.0));
            return Err(differs(&which).into());
        }
        if f.shard.n != n || f.units != first.units {
            return Err(differs("shard counts").into());
        }
    }
    let mut seen = vec![None::<&Path>; n];
    for (p, f) in &files {
        if let Some(other) = seen[f.shard.k - 1] {
            return Err(BadInput(format!(
                "shard {}/{n} is given twice: {} and {}",
                f.shard.k,
                other.display(),
                p.display()
            ))
            .into());
        }
        seen[f.shard.k - 1] = Some(p);
    }
    let missing: Vec<String> =
        seen.iter().enumerate().filter(|(_, s)| s.is_none()).map(|(k, _)| format!("{}/{n}", k + 1)).collect();
    if !missing.is_empty() {
        return Err(BadInput(format!("missing shards: {}", missing.join(", "))).into());
    }
    let units = first.units;
    let (request, inputs) = (first.request.clone(), first.inputs.clone());
    let mut slots: Vec<Option<R>> = (0..units).map(|_| None).collect();
    let mut sources = vec![PathBuf::new(); units];
    for (p, f) in files {
        for (i, r) in f.results {
            if i >= units || !f.shard.owns(i) || slots[i].is_some() {
                return Err(
                    BadInput(format!("{}: unit {i} does not belong to shard {}/{n}", p.display(), f.shard.k)).into()
                );
            }
            slots[i] = Some(r);
            sources[i] = p.clone();
        }
    }
    let results: Option<Vec<R>> = slots.into_iter().collect();
    let results =
        results.ok_or_else(|| BadInput("the shards do not hold every unit (an interrupted shard?)".into()))?;
    Ok(Merged { request, inputs, results, sources })
}

/// Check that the input files still have the digests the shards were run with.
pub fn check_inputs(recorded: &[(String, u64)], now: &[(String, u64)]) -> Result<(), BadInput> {
    for ((name, a), (_, b)) in recorded.iter().zip(now) {
        if a != b {
            return Err(BadInput(format!(
                "{name} has changed since the shards were run: merge refuses a mixed result"
            )));
        }
    }
    if recorded.len() != now.len() {
        return Err(BadInput("the shards were run on other input files".into()));
    }
    Ok(())
}

/// A request as bytes (CBOR), to compare and store.
pub fn encode<T: Serialize>(x: &T) -> StudyResult<Vec<u8>> {
    let mut bytes = Vec::new();
    ciborium::into_writer(x, &mut bytes).map_err(|e| Failure::Internal(format!("encoding a request: {e}")))?;
    Ok(bytes)
}

/// A request back from [`encode`].
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> StudyResult<T> {
    ciborium::from_reader(bytes).map_err(|e| BadInput(format!("a shard's request cannot be read: {e}")).into())
}
