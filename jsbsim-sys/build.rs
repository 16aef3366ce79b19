//! Build script of `jsbsim-sys`: fetches, verifies and compiles JSBSim 1.3.3,
//! then the project's C shim.
//!
//! # Where the JSBSim source comes from (first that is set wins)
//!
//! 1. `JSBSIM_SOURCE_DIR`: an unpacked JSBSim 1.3.3 source tree (the folder
//!    holding `src/`, `aircraft/`, `engine/`, `systems/`).
//! 2. `JSBSIM_TARBALL`: the downloaded source package `jsbsim-1.3.3.tar.gz`,
//!    checked against [`JSBSIM_SHA256`] before it is unpacked.
//! 3. Otherwise the pinned source package is fetched once through pip
//!    (`python3 -m pip download --no-deps --no-binary jsbsim jsbsim==1.3.3`),
//!    checked against [`JSBSIM_SHA256`] and unpacked into the cache. The
//!    interpreter can be chosen with `JSBSIM_PYTHON` (default `python3`).
//!
//! # Cache (JSBSim is compiled once)
//!
//! The cache folder is `JSBSIM_CACHE_DIR` when set (and not empty), else `<target-dir>/jsbsim-cache`
//! (found by walking up from `OUT_DIR`), so that debug, release, `cargo clippy`
//! and `cargo test` builds in one target dir share one compiled library. It holds
//! `download/` (the package), `source-<sha>/` (the unpacked tree) and
//! `lib-<key>/` (the static libraries), where `<key>` hashes the source identity
//! (SHA-256 or tree listing), the compiler and its version, the complete flag
//! list, the target and the recipe version below. The shim is not part of the
//! key: editing it recompiles only the shim. Entries are created in a temporary
//! folder and renamed into place, so an interrupted build never leaves a
//! half-written entry. Delete the folder to force a rebuild.
//!
//! JSBSim is always compiled with `-O2`, `NDEBUG` and without debug info,
//! whatever the Rust profile; the source lists are read from JSBSim's own per-directory
//! `CMakeLists.txt` files (no cmake is needed).

use std::env;
use std::fmt::Write as _;
use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

use sha2::{Digest, Sha256};

/// The JSBSim release this crate bundles.
const JSBSIM_VERSION: &str = "1.3.3";
/// SHA-256 of the pinned source package `jsbsim-1.3.3.tar.gz`.
const JSBSIM_SHA256: &str = "7b2b1f5dc3728f9c5fd98dc95da23c0b12fc31306142373f6d612ebf1a49f899";
/// Bump when the way the library is compiled changes (invalidates `lib-<key>/`).
const RECIPE_VERSION: u32 = 2;
/// Every environment knob this script reads.
const KNOBS: &[&str] = &[
    "JSBSIM_SOURCE_DIR",
    "JSBSIM_TARBALL",
    "JSBSIM_CACHE_DIR",
    "JSBSIM_PYTHON",
    "DOCS_RS",
    "CC",
    "CXX",
    "CFLAGS",
    "CXXFLAGS",
    "AR",
    "CXXSTDLIB",
    "CRATE_CC_NO_DEFAULTS",
];

fn main() {
    for k in KNOBS {
        println!("cargo:rerun-if-env-changed={k}");
    }
    let target = env::var("TARGET").unwrap_or_default();
    for k in ["CC", "CXX", "CFLAGS", "CXXFLAGS", "AR"] {
        println!("cargo:rerun-if-env-changed={k}_{target}");
        println!(
            "cargo:rerun-if-env-changed={k}_{}",
            target.replace('-', "_")
        );
    }
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=shim");

    let out_dir = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let manifest_dir =
        PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));

    #[cfg(feature = "buildtime-bindgen")]
    bindings::generate(&manifest_dir, &out_dir);

    if env::var_os("DOCS_RS").is_some() {
        // docs.rs has no network and needs no native code to render docs.
        println!("cargo:rustc-env=JSBSIM_SYS_SOURCE_ROOT=");
        return;
    }

    let cache = cache_dir(&out_dir);
    mkdir(&cache);
    let source = locate_source(&cache);
    let src_dir = source.root.join("src");

    let lib_dir = build_jsbsim(&cache, &source, &src_dir);
    build_shim(&manifest_dir, &out_dir, &src_dir);

    println!("cargo:rustc-link-search=native={}", out_dir.display());
    println!("cargo:rustc-link-search=native={}", lib_dir.display());
    // Order matters for static archives: users first, providers last.
    println!("cargo:rustc-link-lib=static=jsbsim_shim");
    println!("cargo:rustc-link-lib=static=jsbsim");
    println!("cargo:rustc-link-lib=static=jsbsim_c");
    if let Some(stdlib) = cxx_stdlib(&target) {
        println!("cargo:rustc-link-lib=dylib={stdlib}");
    }
    if !target.contains("windows") {
        println!("cargo:rustc-link-lib=dylib=m");
    }

    // DEP_JSBSIM_ROOT / DEP_JSBSIM_INCLUDE for dependents' build scripts.
    println!("cargo:root={}", source.root.display());
    println!("cargo:include={}", src_dir.display());
    // For the crate itself: `jsbsim_sys::SOURCE_ROOT` (sample aircraft, tests).
    println!(
        "cargo:rustc-env=JSBSIM_SYS_SOURCE_ROOT={}",
        source.root.display()
    );
}

/// Prints a build error and stops the build.
fn fail(msg: &str) -> ! {
    eprintln!("\nerror: jsbsim-sys: {msg}\n");
    std::process::exit(1);
}

fn mkdir(p: &Path) {
    if let Err(e) = fs::create_dir_all(p) {
        fail(&format!("cannot create folder {}: {e}", p.display()));
    }
}

fn how_to_provide() -> String {
    format!(
        "JSBSim {JSBSIM_VERSION}'s source is needed. Provide it in one of three ways:\n\
         \x20 1. set JSBSIM_SOURCE_DIR to an unpacked jsbsim-{JSBSIM_VERSION} source tree \
         (the folder that holds src/, aircraft/, engine/, systems/);\n\
         \x20 2. set JSBSIM_TARBALL to a downloaded jsbsim-{JSBSIM_VERSION}.tar.gz \
         (SHA-256 {JSBSIM_SHA256});\n\
         \x20 3. let the build fetch it: it runs `python3 -m pip download --no-deps \
         --no-binary jsbsim jsbsim=={JSBSIM_VERSION} -d <dir>`, which needs python3 \
         with pip and network access to the Python package index \
         (JSBSIM_PYTHON picks another interpreter)."
    )
}

/// The cache root: `JSBSIM_CACHE_DIR` when set and not empty, else
/// `<target-dir>/jsbsim-cache` (an empty value, as `JSBSIM_CACHE_DIR= cargo
/// build` gives, would otherwise put the cache in the build script's
/// working folder, the crate's sources).
fn cache_dir(out_dir: &Path) -> PathBuf {
    if let Some(d) = env::var_os("JSBSIM_CACHE_DIR").filter(|d| !d.is_empty()) {
        return PathBuf::from(d);
    }
    // OUT_DIR = <target>[/<triple>]/<profile>/build/<pkg>-<hash>/out
    for anc in out_dir.ancestors() {
        if anc.file_name().is_some_and(|n| n == "build") {
            if let Some(profile_dir) = anc.parent() {
                let base = profile_dir.parent().unwrap_or(profile_dir);
                return base.join("jsbsim-cache");
            }
        }
    }
    out_dir.join("jsbsim-cache")
}

/// Where the source tree is and how it is identified in the cache key.
struct Source {
    /// The tree root (holds `src/`, `aircraft/`, `engine/`, `systems/`).
    root: PathBuf,
    /// Identity for the library cache key.
    identity: String,
}

fn locate_source(cache: &Path) -> Source {
    if let Some(dir) = env::var_os("JSBSIM_SOURCE_DIR") {
        let root = PathBuf::from(dir);
        if !root.join("src/FGFDMExec.cpp").is_file() {
            fail(&format!(
                "JSBSIM_SOURCE_DIR={} does not look like a JSBSim source tree \
                 (no src/FGFDMExec.cpp).\n{}",
                root.display(),
                how_to_provide()
            ));
        }
        println!("cargo:rerun-if-changed={}", root.join("src").display());
        let identity = tree_identity(&root.join("src"));
        return Source { root, identity };
    }

    let tarball = if let Some(t) = env::var_os("JSBSIM_TARBALL") {
        let t = PathBuf::from(t);
        println!("cargo:rerun-if-changed={}", t.display());
        if let Err(e) = verify_sha256(&t) {
            fail(&format!("JSBSIM_TARBALL: {e}\n{}", how_to_provide()));
        }
        t
    } else {
        fetch_with_pip(cache)
    };

    let root = unpack(cache, &tarball);
    Source {
        root,
        identity: format!("sha256:{JSBSIM_SHA256}"),
    }
}

/// A cheap identity of a source tree: relative path, size and mtime of every file.
fn tree_identity(dir: &Path) -> String {
    fn walk(base: &Path, dir: &Path, out: &mut Vec<(String, u64, u128)>) {
        let Ok(rd) = fs::read_dir(dir) else { return };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(base, &p, out);
            } else if let Ok(md) = e.metadata() {
                let mtime = md
                    .modified()
                    .ok()
                    .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
                    .map_or(0, |d| d.as_nanos());
                let rel = p.strip_prefix(base).unwrap_or(&p).display().to_string();
                out.push((rel, md.len(), mtime));
            }
        }
    }
    let mut files = Vec::new();
    walk(dir, dir, &mut files);
    files.sort();
    let mut h = Sha256::new();
    h.update(dir.display().to_string().as_bytes());
    for (rel, len, mtime) in &files {
        h.update(format!("{rel}\0{len}\0{mtime}\n").as_bytes());
    }
    format!("tree:{}", hex(&h.finalize()))
}

fn hex(bytes: &[u8]) -> String {
    let mut s = String::with_capacity(bytes.len() * 2);
    for b in bytes {
        let _ = write!(s, "{b:02x}");
    }
    s
}

fn sha256_file(path: &Path) -> std::io::Result<String> {
    let mut f = fs::File::open(path)?;
    let mut h = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            break;
        }
        h.update(&buf[..n]);
    }
    Ok(hex(&h.finalize()))
}

fn verify_sha256(path: &Path) -> Result<(), String> {
    match sha256_file(path) {
        Ok(sum) if sum == JSBSIM_SHA256 => Ok(()),
        Ok(sum) => Err(format!(
            "{} has SHA-256 {sum}, expected {JSBSIM_SHA256} (jsbsim-{JSBSIM_VERSION}.tar.gz)",
            path.display()
        )),
        Err(e) => Err(format!("cannot read {}: {e}", path.display())),
    }
}

/// Downloads the pinned source package once into `<cache>/download/`.
fn fetch_with_pip(cache: &Path) -> PathBuf {
    let dl = cache.join("download");
    mkdir(&dl);
    let name = format!("jsbsim-{JSBSIM_VERSION}.tar.gz");
    let dest = dl.join(&name);
    if dest.is_file() && verify_sha256(&dest).is_ok() {
        return dest;
    }
    let tmp = dl.join(format!("tmp-{}", std::process::id()));
    let _ = fs::remove_dir_all(&tmp);
    mkdir(&tmp);
    let python = env::var("JSBSIM_PYTHON").unwrap_or_else(|_| "python3".to_owned());
    let status = Command::new(&python)
        .args([
            "-m",
            "pip",
            "download",
            "--no-deps",
            "--no-binary",
            "jsbsim",
        ])
        .arg(format!("jsbsim=={JSBSIM_VERSION}"))
        .arg("-d")
        .arg(&tmp)
        .args(["--disable-pip-version-check", "--quiet"])
        .status();
    match status {
        Ok(s) if s.success() => {}
        Ok(s) => fail(&format!(
            "`{python} -m pip download ... jsbsim=={JSBSIM_VERSION}` failed ({s}).\n{}",
            how_to_provide()
        )),
        Err(e) => fail(&format!(
            "cannot run `{python}`: {e}.\n{}",
            how_to_provide()
        )),
    }
    let got = tmp.join(&name);
    if let Err(e) = verify_sha256(&got) {
        let _ = fs::remove_dir_all(&tmp);
        fail(&format!(
            "downloaded package rejected: {e}\n{}",
            how_to_provide()
        ));
    }
    if fs::rename(&got, &dest).is_err() && !dest.is_file() {
        fail(&format!(
            "cannot move {} into {}",
            got.display(),
            dest.display()
        ));
    }
    let _ = fs::remove_dir_all(&tmp);
    dest
}

/// Unpacks a verified package into `<cache>/source-<sha16>/jsbsim-1.3.3/`.
fn unpack(cache: &Path, tarball: &Path) -> PathBuf {
    let dir = cache.join(format!("source-{}", &JSBSIM_SHA256[..16]));
    let root = dir.join(format!("jsbsim-{JSBSIM_VERSION}"));
    if root.join("src/FGFDMExec.cpp").is_file() {
        return root;
    }
    let tmp = cache.join(format!("source-tmp-{}", std::process::id()));
    let _ = fs::remove_dir_all(&tmp);
    mkdir(&tmp);
    let file = fs::File::open(tarball)
        .unwrap_or_else(|e| fail(&format!("cannot open {}: {e}", tarball.display())));
    let mut ar = tar::Archive::new(flate2::read::GzDecoder::new(file));
    if let Err(e) = ar.unpack(&tmp) {
        fail(&format!("cannot unpack {}: {e}", tarball.display()));
    }
    if !tmp
        .join(format!("jsbsim-{JSBSIM_VERSION}/src/FGFDMExec.cpp"))
        .is_file()
    {
        fail(&format!(
            "{} does not contain jsbsim-{JSBSIM_VERSION}/src/FGFDMExec.cpp",
            tarball.display()
        ));
    }
    publish_dir(&tmp, &dir, &root.join("src/FGFDMExec.cpp"));
    root
}

/// Moves a finished `tmp` folder to `dest`, unless another build already put
/// a complete one there (`marker` exists): then ours is discarded, so that a
/// folder another build may be linking from is never removed.
fn publish_dir(tmp: &Path, dest: &Path, marker: &Path) {
    if marker.exists() {
        let _ = fs::remove_dir_all(tmp);
        return;
    }
    // Only an incomplete leftover (an interrupted build) can be here.
    let _ = fs::remove_dir_all(dest);
    if fs::rename(tmp, dest).is_err() {
        if !marker.exists() {
            fail(&format!(
                "cannot move {} into {}",
                tmp.display(),
                dest.display()
            ));
        }
        let _ = fs::remove_dir_all(tmp);
    }
}

/// Reads the library sources from JSBSim's per-directory `CMakeLists.txt`:
/// follows `add_subdirectory(...)` from `src/` and collects the entries of
/// `set(SOURCES ...)` and `list(APPEND SOURCES ...)`. Executables
/// (`add_executable`: `JSBSim.cpp`, the MSIS test main) are never listed in
/// `SOURCES`, and header-only `.c` files (`xmltok_impl.c`, `xmltok_ns.c`)
/// sit in `HEADERS`, so neither is compiled. The bundled expat is used
/// (`SYSTEM_EXPAT` is OFF by default), so its `list(APPEND SOURCES ...)` applies.
fn cmake_sources(src_dir: &Path) -> Vec<PathBuf> {
    fn strip_comments(text: &str) -> String {
        text.lines()
            .map(|l| l.split('#').next().unwrap_or(""))
            .collect::<Vec<_>>()
            .join("\n")
    }
    /// Yields (command, args) for every `command(args)` call in the file.
    fn calls(text: &str) -> Vec<(String, Vec<String>)> {
        let mut out = Vec::new();
        let mut rest = text;
        while let Some(open) = rest.find('(') {
            let head = &rest[..open];
            let cmd = head
                .rsplit(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .next()
                .unwrap_or("")
                .to_ascii_lowercase();
            let Some(close) = rest[open..].find(')') else {
                break;
            };
            let args = rest[open + 1..open + close]
                .split_whitespace()
                .map(str::to_owned)
                .collect();
            out.push((cmd, args));
            rest = &rest[open + close + 1..];
        }
        out
    }
    fn visit(dir: &Path, out: &mut Vec<PathBuf>) {
        let cm = dir.join("CMakeLists.txt");
        let text = fs::read_to_string(&cm)
            .unwrap_or_else(|e| fail(&format!("cannot read {}: {e}", cm.display())));
        for (cmd, args) in calls(&strip_comments(&text)) {
            match (cmd.as_str(), args.as_slice()) {
                ("add_subdirectory", [sub, ..]) => visit(&dir.join(sub), out),
                ("set", [var, files @ ..]) if var == "SOURCES" => {
                    out.extend(files.iter().map(|f| dir.join(f)));
                }
                ("list", [op, var, files @ ..]) if op == "APPEND" && var == "SOURCES" => {
                    out.extend(files.iter().map(|f| dir.join(f)));
                }
                _ => {}
            }
        }
    }
    let mut out = Vec::new();
    visit(src_dir, &mut out);
    for f in &out {
        if !f.is_file() {
            fail(&format!(
                "{} is listed in JSBSim's CMakeLists.txt but missing",
                f.display()
            ));
        }
    }
    if out.len() < 100 {
        fail(&format!(
            "only {} sources found in {}/**/CMakeLists.txt; is the tree complete?",
            out.len(),
            src_dir.display()
        ));
    }
    out
}

fn base_build(src_dir: &Path, cpp: bool, quiet: bool) -> cc::Build {
    let mut b = cc::Build::new();
    b.cpp(cpp)
        .opt_level(2)
        .debug(false)
        .pic(true)
        .warnings(!quiet)
        .cargo_metadata(false)
        .define("JSBSIM_VERSION", format!("\"{JSBSIM_VERSION}\"").as_str())
        // As a CMake Release build (and JSBSim's Python wheel): JSBSim's
        // assert()s would abort the whole process on a NaN state (FGTable),
        // where the shim and the wrapper report divergence as an error.
        // The shim gets it too, so that inline code agrees (ODR).
        .define("NDEBUG", None);
    if cpp {
        b.std("c++17");
    }
    let target = env::var("TARGET").unwrap_or_default();
    if target.contains("windows") {
        b.define("_USE_MATH_DEFINES", None)
            .define("JSBSIM_STATIC_LINK", None)
            .define("XML_STATIC", None)
            .define("NOMINMAX", None);
    } else if quiet {
        b.flag("-w");
    }
    if quiet || target.contains("msvc") {
        b.include(src_dir);
    } else {
        // JSBSim's headers as system headers: warnings only for our own code.
        b.flag("-isystem")
            .flag(src_dir.display().to_string().as_str());
    }
    b
}

/// Compiles JSBSim into `<cache>/lib-<key>/{libjsbsim.a, libjsbsim_c.a}` once.
fn build_jsbsim(cache: &Path, source: &Source, src_dir: &Path) -> PathBuf {
    let sources = cmake_sources(src_dir);
    let (cxx_files, c_files): (Vec<_>, Vec<_>) = sources
        .iter()
        .cloned()
        .partition(|p| p.extension().is_some_and(|e| e != "c"));

    let cxx = base_build(src_dir, true, true);
    let c = base_build(src_dir, false, true);

    // Cache key: source identity, compilers (path, version, flags), target, recipe.
    let mut key = Sha256::new();
    key.update(source.identity.as_bytes());
    key.update(format!("recipe {RECIPE_VERSION}\n").as_bytes());
    key.update(env::var("TARGET").unwrap_or_default().as_bytes());
    for (b, name) in [(&cxx, "c++"), (&c, "c")] {
        let tool = b.get_compiler();
        key.update(name.as_bytes());
        key.update(tool.path().display().to_string().as_bytes());
        for a in tool.args() {
            key.update(b"\0");
            key.update(a.to_string_lossy().as_bytes());
        }
        if let Ok(o) = Command::new(tool.path()).arg("--version").output() {
            key.update(&o.stdout);
        }
    }
    for f in &sources {
        key.update(
            f.strip_prefix(src_dir)
                .unwrap_or(f)
                .display()
                .to_string()
                .as_bytes(),
        );
    }
    let key = hex(&key.finalize());
    let lib_dir = cache.join(format!("lib-{}", &key[..16]));
    let stamp = lib_dir.join("complete");
    if stamp.is_file() {
        return lib_dir;
    }

    let tmp = cache.join(format!("lib-tmp-{}-{}", &key[..16], std::process::id()));
    let _ = fs::remove_dir_all(&tmp);
    mkdir(&tmp);
    let started = std::time::Instant::now();
    println!(
        "cargo:warning=jsbsim-sys: compiling JSBSim {JSBSIM_VERSION} ({} files) once into {}",
        sources.len(),
        lib_dir.display()
    );
    let mut c = c;
    c.out_dir(&tmp).files(&c_files);
    if let Err(e) = c.try_compile("jsbsim_c") {
        fail(&format!("compiling JSBSim's C sources failed: {e}"));
    }
    let mut cxx = cxx;
    cxx.out_dir(&tmp).files(&cxx_files);
    if let Err(e) = cxx.try_compile("jsbsim") {
        fail(&format!("compiling JSBSim's C++ sources failed: {e}"));
    }
    // Keep only the archives; the object files are not needed any more.
    if let Ok(rd) = fs::read_dir(&tmp) {
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                let _ = fs::remove_dir_all(&p);
            } else if p.extension().is_some_and(|x| x == "o" || x == "obj") {
                let _ = fs::remove_file(&p);
            }
        }
    }
    let secs = started.elapsed().as_secs_f64();
    let _ = fs::write(
        tmp.join("complete"),
        format!("JSBSim {JSBSIM_VERSION} compiled in {secs:.1} s\nkey {key}\n"),
    );
    publish_dir(&tmp, &lib_dir, &stamp);
    lib_dir
}

fn build_shim(manifest_dir: &Path, out_dir: &Path, src_dir: &Path) {
    let shim = manifest_dir.join("shim");
    // Our own code is compiled with warnings (JSBSim's are silenced).
    let mut b = base_build(src_dir, true, false);
    b.out_dir(out_dir)
        .include(&shim)
        .file(shim.join("jsbsim_shim.cpp"));
    if let Err(e) = b.try_compile("jsbsim_shim") {
        fail(&format!("compiling the shim failed: {e}"));
    }
}

/// The C++ standard library to link, as the `cc` crate would choose it.
fn cxx_stdlib(target: &str) -> Option<&'static str> {
    if let Ok(v) = env::var("CXXSTDLIB") {
        return match v.as_str() {
            "" => None,
            "c++" => Some("c++"),
            "stdc++" => Some("stdc++"),
            _ => Some("stdc++"),
        };
    }
    if target.contains("msvc") {
        None
    } else if target.contains("apple") || target.contains("freebsd") || target.contains("openbsd") {
        Some("c++")
    } else {
        Some("stdc++")
    }
}

#[cfg(feature = "buildtime-bindgen")]
mod bindings {
    use std::path::Path;

    /// Runs bindgen on the shim's C header into `OUT_DIR/bindings.rs`.
    pub fn generate(manifest_dir: &Path, out_dir: &Path) {
        let header = manifest_dir.join("shim/jsbsim_shim.h");
        let b = bindgen::Builder::default()
            .header(header.display().to_string())
            .allowlist_function("jsb_.*")
            .allowlist_type("jsb_.*")
            .allowlist_var("JSB_.*")
            .default_enum_style(bindgen::EnumVariation::Consts)
            .prepend_enum_name(false)
            .layout_tests(false)
            .generate_comments(true)
            .raw_line(super::BINDINGS_PREAMBLE)
            .generate()
            .unwrap_or_else(|e| {
                super::fail(&format!("bindgen failed on {}: {e}", header.display()))
            });
        b.write_to_file(out_dir.join("bindings.rs"))
            .unwrap_or_else(|e| super::fail(&format!("cannot write bindings: {e}")));
    }
}

/// First lines of the generated bindings (kept identical in `src/bindings.rs`).
#[cfg(feature = "buildtime-bindgen")]
const BINDINGS_PREAMBLE: &str =
    "// Generated by bindgen from shim/jsbsim_shim.h; regenerate with\n\
// scripts/gen-bindings.sh. Do not edit by hand.";
