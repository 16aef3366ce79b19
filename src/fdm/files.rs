//! What JSBSim will read for a model, checked before it reads it: the
//! model's files (its own folder, and the engines, thrusters and systems it
//! names, found where JSBSim finds them: `aircraft/<model>/Engines` then the
//! engine path, `aircraft/<model>/Systems` then the systems path), each
//! within a size limit and nested no deeper than [`MAX_XML_DEPTH`].
//! JSBSim's XML handling recurses per element, so a deeply nested file
//! overflows its stack and aborts the process (exit 134, no message); here
//! it is an error naming the file before JSBSim sees it. The same list is
//! the provenance of an existing aircraft (every file it flies with).

use std::path::{Path, PathBuf};

use super::{FdmError, FdmPaths};

/// The deepest element nesting accepted in a file JSBSim reads. Real
/// aircraft nest a few tens deep (JSBSim's catalogue: at most 12, tested);
/// JSBSim's recursion overflows a thread's stack some thousands deep.
pub const MAX_XML_DEPTH: usize = 256;

/// The largest file JSBSim is given (the catalogue's largest is about
/// 1 MB).
pub const MAX_MODEL_FILE_BYTES: u64 = 32 << 20;

/// The deepest element nesting of an XML text (comments, CDATA,
/// declarations and processing instructions skipped; quoted attribute
/// values may hold `>`).
pub fn xml_depth(text: &str) -> usize {
    let b = text.as_bytes();
    let (mut i, mut depth, mut max) = (0usize, 0usize, 0usize);
    let find = |from: usize, pat: &[u8]| {
        b[from.min(b.len())..]
            .windows(pat.len())
            .position(|w| w == pat)
            .map_or(b.len(), |p| from + p + pat.len())
    };
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = find(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = find(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = find(i + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = find(i + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = find(i + 2, b">");
        } else {
            // An opening tag: to its end, quotes respected.
            let mut j = i + 1;
            let mut quote = None;
            while j < b.len() {
                match (quote, b[j]) {
                    (None, q @ (b'"' | b'\'')) => quote = Some(q),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            let self_closing = j > i + 1 && b[j - 1] == b'/';
            if !self_closing {
                depth += 1;
                max = max.max(depth);
            }
            i = j + 1;
        }
    }
    max
}

/// The `file="..."` attributes of the elements named `tags` in `text`.
fn file_attributes(text: &str, tags: &[&str]) -> Vec<String> {
    let mut out = Vec::new();
    for tag in tags {
        let open = format!("<{tag}");
        let mut at = 0;
        while let Some(p) = text[at..].find(&open) {
            let start = at + p + open.len();
            at = start;
            // The next character ends the name (`<engine ` not `<engines`).
            if !text[start..].starts_with(|c: char| c.is_whitespace()) {
                continue;
            }
            let end = text[start..].find('>').map_or(text.len(), |e| start + e);
            let attrs = &text[start..end];
            for q in ['"', '\''] {
                let key = format!("file={q}");
                if let Some(k) = attrs.find(&key) {
                    let v = &attrs[k + key.len()..];
                    if let Some(e) = v.find(q) {
                        out.push(v[..e].to_string());
                    }
                }
            }
        }
    }
    out
}

/// `name` with `.xml` appended unless it has it (as JSBSim does).
fn with_xml(name: &str) -> String {
    if name.ends_with(".xml") {
        name.to_string()
    } else {
        format!("{name}.xml")
    }
}

/// Reads one of the model's files within [`MAX_MODEL_FILE_BYTES`].
fn read(path: &Path) -> Result<String, FdmError> {
    crate::report::read_to_string_limited(path, MAX_MODEL_FILE_BYTES)
        .map_err(|e| FdmError::Invalid(format!("aircraft file: {e}")))
}

/// Every file JSBSim reads for model `model` under `paths` that exists:
/// every file below its folder `aircraft/<model>/` (sorted), then the
/// engine, thruster and system files it names that live outside it (in
/// the engine and systems paths), sorted and without repeats.
///
/// # Errors
/// [`FdmError::Invalid`] naming a file that cannot be read (the model file
/// missing included) or is larger than [`MAX_MODEL_FILE_BYTES`].
pub fn model_files(paths: &FdmPaths, model: &str) -> Result<Vec<PathBuf>, FdmError> {
    let dir = paths.root.join(&paths.aircraft).join(model);
    let main = dir.join(format!("{model}.xml"));
    let text = read(&main)?;
    let mut files = Vec::new();
    let mut stack = vec![dir.clone()];
    while let Some(d) = stack.pop() {
        let entries = std::fs::read_dir(&d)
            .map_err(|e| FdmError::Invalid(format!("aircraft folder {}: {e}", d.display())))?;
        for e in entries {
            let p = e
                .map_err(|e| FdmError::Invalid(format!("aircraft folder {}: {e}", d.display())))?
                .path();
            if p.is_dir() {
                stack.push(p);
            } else {
                files.push(p);
            }
        }
    }
    files.sort();
    let mut outside = Vec::new();
    let engines = file_attributes(&text, &["engine", "thruster"]);
    let systems = file_attributes(&text, &["system", "autopilot", "flight_control"]);
    for (names, own, shared) in [
        (engines, "Engines", &paths.engine),
        (systems, "Systems", &paths.systems),
    ] {
        for n in names {
            let f = with_xml(&n);
            let local = dir.join(own).join(&f);
            if !local.is_file() {
                let p = paths.root.join(shared).join(&f);
                if p.is_file() {
                    outside.push(p);
                }
            }
        }
    }
    outside.sort();
    outside.dedup();
    files.extend(outside);
    Ok(files)
}

/// The thruster file of each engine of model `model`, in the engines'
/// order (`<thruster file=...>`, found in the model's `Engines/` folder,
/// then in the engine path, as JSBSim looks); `None` for one not found.
///
/// # Errors
/// [`FdmError::Invalid`] when the model file cannot be read.
pub fn thruster_files(paths: &FdmPaths, model: &str) -> Result<Vec<Option<PathBuf>>, FdmError> {
    propulsion_files(paths, model, "thruster")
}

/// The files named by the model file's `<tag file=...>` elements, in order,
/// each found in the model's `Engines/` folder, then in the engine path
/// (as JSBSim looks); `None` for one not found.
fn propulsion_files(
    paths: &FdmPaths,
    model: &str,
    tag: &str,
) -> Result<Vec<Option<PathBuf>>, FdmError> {
    let dir = paths.root.join(&paths.aircraft).join(model);
    let text = read(&dir.join(format!("{model}.xml")))?;
    Ok(file_attributes(&text, &[tag])
        .into_iter()
        .map(|n| {
            let f = with_xml(&n);
            [
                dir.join("Engines").join(&f),
                paths.root.join(&paths.engine).join(&f),
            ]
            .into_iter()
            .find(|p| p.is_file())
        })
        .collect())
}

/// The engine files of `model`, one per `<engine file=...>` in the model
/// file's order, found as [`thruster_files`] finds the thrusters.
///
/// # Errors
/// [`FdmError::Invalid`] when the model file cannot be read.
pub fn engine_files(paths: &FdmPaths, model: &str) -> Result<Vec<Option<PathBuf>>, FdmError> {
    propulsion_files(paths, model, "engine")
}

/// The root element's name of an XML file (`turbine_engine`,
/// `propeller`), `None` when it cannot be read or parsed.
fn root_tag(path: &Path) -> Option<String> {
    let text = read(path).ok()?;
    let doc = roxmltree::Document::parse(&text).ok()?;
    Some(doc.root_element().tag_name().name().to_string())
}

/// The first engine of `model` that JSBSim 1.3.3 cannot make drive its
/// thruster: a `turbine_engine` whose thruster is a `propeller`.
/// `FGTurbine` hands its thruster its thrust in lbf, and `FGPropeller`
/// takes that number as the engine's power in ft lbf/s (the C130's t56,
/// 10,080 lbf of military thrust, turns its propeller with about 18 hp: 5
/// rpm, no thrust); a turboprop is JSBSim's `turboprop_engine`, or a
/// `turbine_engine` with a `direct` thruster. Returns the engine's index
/// and its engine and thruster files.
///
/// # Errors
/// [`FdmError::Invalid`] when the model file cannot be read.
pub fn turbine_driving_a_propeller(
    paths: &FdmPaths,
    model: &str,
) -> Result<Option<(usize, PathBuf, PathBuf)>, FdmError> {
    let engines = engine_files(paths, model)?;
    let thrusters = thruster_files(paths, model)?;
    for (i, (e, t)) in engines.into_iter().zip(thrusters).enumerate() {
        let (Some(e), Some(t)) = (e, t) else { continue };
        if root_tag(&e).as_deref() == Some("turbine_engine")
            && root_tag(&t).as_deref() == Some("propeller")
        {
            return Ok(Some((i, e, t)));
        }
    }
    Ok(None)
}

/// Whether `model`'s model file has a retractable landing gear unit
/// (`<retractable>` with a non-zero value, JSBSim's `FGLGear`): such an
/// aircraft cruises with its gear up.
///
/// # Errors
/// [`FdmError::Invalid`] when the model file cannot be read or parsed.
pub fn has_retractable_gear(paths: &FdmPaths, model: &str) -> Result<bool, FdmError> {
    let file = paths
        .root
        .join(&paths.aircraft)
        .join(model)
        .join(format!("{model}.xml"));
    let text = read(&file)?;
    let doc = roxmltree::Document::parse(&text)
        .map_err(|e| FdmError::Invalid(format!("aircraft file {}: {e}", file.display())))?;
    Ok(doc.descendants().any(|n| {
        n.has_tag_name("retractable")
            && n.text()
                .and_then(|t| t.trim().parse::<f64>().ok())
                .is_some_and(|v| v != 0.0)
    }))
}

/// Checks every XML file of `model` that JSBSim will read (see
/// [`model_files`]) for its size and its nesting.
///
/// # Errors
/// [`FdmError::Invalid`] naming the file: too large, unreadable, or nested
/// deeper than [`MAX_XML_DEPTH`].
pub fn check_model_files(paths: &FdmPaths, model: &str) -> Result<(), FdmError> {
    for f in model_files(paths, model)? {
        if f.extension().is_none_or(|e| e != "xml") {
            continue;
        }
        let depth = xml_depth(&read(&f)?);
        if depth > MAX_XML_DEPTH {
            return Err(FdmError::Invalid(format!(
                "aircraft file {} nests its elements {depth} deep (at most {MAX_XML_DEPTH}): \
                 refused before JSBSim reads it (its parser would overflow its stack)",
                f.display()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_counts_elements_not_comments_or_quotes() {
        assert_eq!(xml_depth("<a><b/><c><d>x</d></c></a>"), 3);
        assert_eq!(
            xml_depth(
                "<?xml version=\"1.0\"?><!-- <x><y><z> --><a t=\"<b>\"><![CDATA[<q><r>]]></a>"
            ),
            1
        );
        assert_eq!(xml_depth(&"<a>".repeat(1000)), 1000);
    }

    #[test]
    fn file_attributes_of_named_elements_only() {
        let t = r#"<engines/><engine file="eng"><thruster file='prop'/></engine><system name="x"/><system file="s"/>"#;
        assert_eq!(file_attributes(t, &["engine", "thruster"]), ["eng", "prop"]);
        assert_eq!(file_attributes(t, &["system"]), ["s"]);
    }
}
