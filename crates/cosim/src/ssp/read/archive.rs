//! Unpacking an `.ssp` archive, through the FMU importer's extraction
//! ([`fmi2_host::archive`]): the same entry-name checks and the same cap on the unpacked size.

use super::SspError;
use fmi2_host::HostError;
use fmi2_host::archive::{Archive, MAX_UNPACKED_BYTES};
use std::path::Path;

/// The file that marks a folder as unpacked by [`unpack`] (and so safe to empty).
const UNPACKED_MARK: &str = ".unpacked-by-orchestrator";

/// Unpacks the `.ssp` archive `path` into `dir` (emptied first if an earlier unpack made it),
/// refusing entries that would leave it and archives that unpack to more than
/// [`MAX_UNPACKED_BYTES`] (16 GiB).
pub(super) fn unpack(path: &Path, dir: &Path) -> Result<(), SspError> {
    unpack_capped(path, dir, MAX_UNPACKED_BYTES)
}

/// [`unpack`] with the cap `max_bytes`.
fn unpack_capped(path: &Path, dir: &Path, max_bytes: u64) -> Result<(), SspError> {
    // Opened first: a file that is not a zip leaves `dir` alone.
    let archive = Archive::open(path).map_err(|e| ssp_error(path, e))?;
    // Only a folder this function made is emptied: `--out .` must not delete a user's `ssp/`.
    if dir.exists() {
        if !dir.join(UNPACKED_MARK).is_file() {
            return Err(SspError {
                file: dir.display().to_string(),
                line: None,
                message: format!(
                    "exists and was not unpacked by orchestrator (no {UNPACKED_MARK}): remove it or choose another --out"
                ),
            });
        }
        std::fs::remove_dir_all(dir).map_err(|e| SspError::io(dir, &e))?;
    }
    std::fs::create_dir_all(dir).map_err(|e| SspError::io(dir, &e))?;
    std::fs::write(dir.join(UNPACKED_MARK), b"")
        .map_err(|e| SspError::io(&dir.join(UNPACKED_MARK), &e))?;
    archive
        .extract(dir, max_bytes)
        .map_err(|e| ssp_error(path, e))
}

/// An extraction error as the SSP reader words it: the archive (or, for a file that cannot be
/// written, that file) and what is wrong.
fn ssp_error(path: &Path, e: HostError) -> SspError {
    let err = |message: String| SspError {
        file: path.display().to_string(),
        line: None,
        message,
    };
    match e {
        HostError::NotFound { .. } => err("system file does not exist".to_string()),
        HostError::Read { source, .. } => err(source.to_string()),
        HostError::NotZip { source, .. } => {
            err(format!("not an .ssp: not a zip archive ({source})"))
        }
        HostError::CorruptZip { entry, message, .. } => {
            err(format!("corrupt entry '{entry}': {message}"))
        }
        HostError::UnsafeEntry { entry, .. } => err(format!(
            "entry '{entry}' would be written outside the folder it is unpacked into"
        )),
        HostError::Unpack { dir, source, .. } => SspError::io(&dir, &source),
        HostError::TooLarge { .. } => {
            // "'x.ssp' unpacks to more than 16 GiB: refused", without the path `file` holds.
            let m = e.to_string();
            let named = format!("'{}' ", path.display());
            err(m
                .strip_prefix(&named)
                .map_or_else(|| m.clone(), str::to_string))
        }
        other => err(other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ssp(path: &Path, entries: &[(&str, &[u8])]) {
        let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
        for (name, bytes) in entries {
            zip.start_file(*name, zip::write::SimpleFileOptions::default())
                .unwrap();
            std::io::Write::write_all(&mut zip, bytes).unwrap();
        }
        zip.finish().unwrap();
    }

    #[test]
    fn the_cap_and_unsafe_names_are_refused_with_the_archive_named() {
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("x.ssp");
        ssp(&path, &[("SystemStructure.ssd", b"0123456789")]);
        unpack_capped(&path, &tmp.path().join("ok"), 10).unwrap();
        let e = unpack_capped(&path, &tmp.path().join("big"), 9).unwrap_err();
        assert_eq!(e.file, path.display().to_string());
        assert_eq!(e.message, "unpacks to more than 9 bytes: refused");
        ssp(&path, &[("../evil", b"x")]);
        let e = unpack(&path, &tmp.path().join("evil")).unwrap_err();
        assert!(
            e.message.contains("'../evil' would be written outside"),
            "{e}"
        );
        std::fs::write(&path, b"not a zip").unwrap();
        let e = unpack(&path, &tmp.path().join("ok")).unwrap_err();
        assert!(
            e.message.starts_with("not an .ssp: not a zip archive"),
            "{e}"
        );
        // A file that is not a zip leaves the earlier unpack alone.
        assert!(tmp.path().join("ok/SystemStructure.ssd").is_file());
    }
}
