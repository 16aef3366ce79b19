//! Build script of the `imcpitch` crate (not of `jsbsim-sys`, which stays
//! free of git): it records what the program was built from, for
//! `--version` and for the campaign provenance (a rebuilt binary must not
//! resume into a folder of another build unnoticed):
//!
//! - `IMCPITCH_SOURCE_SHA256`: SHA-256 of the sources the binary is made
//!   of (the crate's and `jsbsim-sys`'s sources, manifests and lock file,
//!   and the aircraft, vehicle and campaign files it embeds), each fed as
//!   its relative path, a NUL, its length and its bytes, in sorted path
//!   order: the same for every checkout of the same files, with or without
//!   git;
//! - `IMCPITCH_GIT_REV`: the commit (`git rev-parse --short=12 HEAD`, with
//!   `-modified` when tracked files differ from it), or `unknown` where
//!   there is no git or no repository (a source package). Git is asked, not
//!   needed.

use std::path::{Path, PathBuf};
use std::process::Command;

use sha2::{Digest, Sha256};

/// What the binary is built from, relative to the crate root.
const SOURCES: [&str; 11] = [
    "Cargo.toml",
    "Cargo.lock",
    "build.rs",
    "src",
    "aircraft",
    "campaigns",
    "vehicles",
    "jsbsim-sys/Cargo.toml",
    "jsbsim-sys/build.rs",
    "jsbsim-sys/src",
    "jsbsim-sys/shim",
];

fn files_below(root: &Path, rel: &Path, out: &mut Vec<PathBuf>) {
    let abs = root.join(rel);
    if abs.is_file() {
        out.push(rel.to_path_buf());
        return;
    }
    let Ok(entries) = std::fs::read_dir(&abs) else {
        return;
    };
    for e in entries.flatten() {
        files_below(root, &rel.join(e.file_name()), out);
    }
}

fn git(root: &Path, args: &[&str]) -> Option<String> {
    let o = Command::new("git")
        .arg("-C")
        .arg(root)
        .args(args)
        .output()
        .ok()?;
    o.status
        .success()
        .then(|| String::from_utf8_lossy(&o.stdout).trim().to_string())
}

fn main() {
    let root = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let mut files = Vec::new();
    for s in SOURCES {
        println!("cargo:rerun-if-changed={s}");
        files_below(&root, Path::new(s), &mut files);
    }
    files.sort();
    let mut h = Sha256::new();
    for rel in &files {
        let bytes = std::fs::read(root.join(rel)).unwrap_or_default();
        h.update(rel.to_string_lossy().replace('\\', "/").as_bytes());
        h.update([0u8]);
        h.update((bytes.len() as u64).to_le_bytes());
        h.update(&bytes);
    }
    let digest: String = h.finalize().iter().map(|b| format!("{b:02x}")).collect();
    println!("cargo:rustc-env=IMCPITCH_SOURCE_SHA256={digest}");

    let rev = git(&root, &["rev-parse", "--short=12", "HEAD"]);
    let rev = match rev {
        Some(r) if !r.is_empty() => {
            let modified = git(&root, &["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            // Rebuild when HEAD moves (a commit, a checkout).
            for p in ["--git-path", "--git-common-dir"] {
                let arg = if p == "--git-path" {
                    vec![p, "HEAD"]
                } else {
                    vec![p]
                };
                if let Some(d) = git(&root, &arg) {
                    let d = root.join(d);
                    if p == "--git-path" {
                        println!("cargo:rerun-if-changed={}", d.display());
                    } else {
                        println!("cargo:rerun-if-changed={}", d.join("refs").display());
                        println!("cargo:rerun-if-changed={}", d.join("packed-refs").display());
                    }
                }
            }
            if modified {
                format!("{r}-modified")
            } else {
                r
            }
        }
        _ => "unknown".to_string(),
    };
    println!("cargo:rustc-env=IMCPITCH_GIT_REV={rev}");
}
