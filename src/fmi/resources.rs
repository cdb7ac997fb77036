//! The FMU's resources folder (fmi2Instantiate's fmuResourceLocation, a file URI): an FMU made
//! with other start values (`hydrowave fmu --start`, `hydrowave diagnose`) carries them in
//! `resources/start_values.json`, because an importer need not pass modelDescription's start
//! values to the FMU, and the FMU must then start from them itself.

use crate::model::Parameters;
use std::path::PathBuf;

pub const START_VALUES: &str = "start_values.json";

/// The local path of a `file:` URI (with percent-escapes decoded); `None` for other schemes.
pub fn uri_to_path(uri: &str) -> Option<PathBuf> {
    let rest = uri
        .strip_prefix("file://")
        .or_else(|| uri.strip_prefix("file:"))?;
    // file://host/path: only the local host (empty or "localhost") is ours.
    let rest = rest.strip_prefix("localhost").unwrap_or(rest);
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(PathBuf::from(String::from_utf8(out).ok()?))
}

/// The start values: the defaults, overridden by `start_values.json` when the resources (a
/// file URI, as FMI 2.0 gives them) hold one.
pub fn start_values(resource_location: &str) -> Result<Parameters, crate::files::FileError> {
    start_values_in(uri_to_path(resource_location))
}

/// `start_values` for the resources folder `dir` (a native path, as FMI 3.0 gives it).
pub fn start_values_in(dir: Option<PathBuf>) -> Result<Parameters, crate::files::FileError> {
    use crate::files::FileError;
    let mut p = Parameters::default();
    let Some(dir) = dir else {
        return Ok(p);
    };
    let file = dir.join(START_VALUES);
    let text = match std::fs::read_to_string(&file) {
        Ok(t) => t,
        Err(_) => return Ok(p),
    };
    let values: std::collections::BTreeMap<String, f64> = serde_json::from_str(&text)
        .map_err(|e| FileError::Content(format!("{}: {e}", file.display())))?;
    for (k, v) in values {
        p.set_by_name(&k, v)
            .map_err(|e| FileError::Content(format!("{}: {e}", file.display())))?;
    }
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_become_paths() {
        assert_eq!(
            uri_to_path("file:///tmp/a%20b/resources"),
            Some(PathBuf::from("/tmp/a b/resources"))
        );
        assert_eq!(uri_to_path("file:/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(
            uri_to_path("file://localhost/tmp/x"),
            Some(PathBuf::from("/tmp/x"))
        );
        assert_eq!(uri_to_path("http://example.org/x"), None);
    }
}
