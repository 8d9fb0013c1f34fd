//! Unpacking a zip archive (an FMU, or an SSP through [`extract`]): the temporary folder, safe
//! extraction with a cap on the unpacked size, the `resources/` URI and its percent-decoding.

use crate::HostError;
use std::fs::File;
use std::io::{self, Read, Seek, Write};
use std::path::{Component, Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};
use zip::ZipArchive;
use zip::result::ZipError;

/// A uniquely named folder under [`std::env::temp_dir`], removed (with its contents) on drop.
#[derive(Debug)]
pub(crate) struct UnpackedDir {
    path: PathBuf,
}

impl UnpackedDir {
    /// Creates `<tmp>/fmi2-host-<pid>-<attempt>-<nanos>` (mode 0700 on Unix). `create_dir`
    /// fails if the name exists, so a collision is retried with the next attempt number: no
    /// process-global counter is needed.
    pub(crate) fn create() -> io::Result<UnpackedDir> {
        let base = std::env::temp_dir();
        let base = std::fs::canonicalize(&base).unwrap_or(base);
        let pid = std::process::id();
        let mut builder = std::fs::DirBuilder::new();
        #[cfg(unix)]
        {
            use std::os::unix::fs::DirBuilderExt;
            builder.mode(0o700);
        }
        for attempt in 0u32..10_000 {
            let nanos = SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos());
            let path = base.join(format!("fmi2-host-{pid}-{attempt}-{nanos}"));
            match builder.create(&path) {
                Ok(()) => return Ok(UnpackedDir { path }),
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(e),
            }
        }
        Err(io::Error::new(
            io::ErrorKind::AlreadyExists,
            "could not find a free temporary folder name",
        ))
    }

    /// The folder.
    pub(crate) fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for UnpackedDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

/// The relative path an entry name stands for, or `None` if it is absolute, has a drive or
/// root, or a `..` component (either separator counts). `.` and empty components are dropped.
pub fn safe_relative_path(name: &str) -> Option<PathBuf> {
    if name.starts_with('/') || name.starts_with('\\') {
        return None;
    }
    let mut out = PathBuf::new();
    for part in name.split(['/', '\\']) {
        match part {
            "" | "." => {}
            ".." => return None,
            p if p.contains(':') => return None, // `C:` drive prefixes, alternate streams
            p => out.push(p),
        }
    }
    if out.components().any(|c| !matches!(c, Component::Normal(_))) {
        return None;
    }
    Some(out)
}

/// Opens the archive, mapping the errors to [`HostError`].
pub(crate) fn open_archive(path: &Path) -> Result<ZipArchive<File>, HostError> {
    let file = match File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return Err(HostError::NotFound {
                path: path.to_path_buf(),
            });
        }
        Err(e) => {
            return Err(HostError::Read {
                path: path.to_path_buf(),
                source: e,
            });
        }
    };
    if file.metadata().map(|m| m.is_dir()).unwrap_or(false) {
        return Err(HostError::Read {
            path: path.to_path_buf(),
            source: io::Error::other("is a directory"),
        });
    }
    ZipArchive::new(file).map_err(|source| match source {
        ZipError::Io(e) => HostError::Read {
            path: path.to_path_buf(),
            source: e,
        },
        source => HostError::NotZip {
            path: path.to_path_buf(),
            source,
        },
    })
}

/// Reads `modelDescription.xml` from the archive root as text.
pub(crate) fn read_model_description<R: Read + Seek>(
    path: &Path,
    archive: &mut ZipArchive<R>,
) -> Result<String, HostError> {
    const NAME: &str = "modelDescription.xml";
    let mut entry = match archive.by_name(NAME) {
        Ok(e) => e,
        Err(ZipError::FileNotFound) => {
            return Err(HostError::NoModelDescription {
                path: path.to_path_buf(),
            });
        }
        Err(e) => return Err(corrupt(path, NAME, e.to_string())),
    };
    let mut bytes = Vec::new();
    entry
        .read_to_end(&mut bytes)
        .map_err(|e| corrupt(path, NAME, e.to_string()))?;
    let text = String::from_utf8(bytes).map_err(|e| HostError::Xml {
        path: path.to_path_buf(),
        line: None,
        column: None,
        message: format!("not valid UTF-8 ({e})"),
    })?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// The folder names directly under `binaries/` in the archive.
pub(crate) fn binary_platforms<R: Read + Seek>(archive: &ZipArchive<R>) -> Vec<String> {
    let mut out: Vec<String> = archive
        .file_names()
        .filter_map(|n| {
            n.replace('\\', "/")
                .strip_prefix("binaries/")
                .map(str::to_string)
        })
        .filter_map(|rest| rest.split('/').next().map(str::to_string))
        .filter(|p| !p.is_empty())
        .collect();
    out.sort();
    out.dedup();
    out
}

fn corrupt(path: &Path, entry: &str, message: String) -> HostError {
    HostError::CorruptZip {
        path: path.to_path_buf(),
        entry: entry.to_string(),
        message,
    }
}

/// Every entry's name, the relative path it is written to, and whether it is a folder; an
/// error for the first name that would leave the unpacking folder.
pub(crate) fn entry_targets<R: Read + Seek>(
    path: &Path,
    archive: &mut ZipArchive<R>,
) -> Result<Vec<(String, PathBuf, bool)>, HostError> {
    let mut targets = Vec::with_capacity(archive.len());
    for i in 0..archive.len() {
        let entry = archive
            .by_index_raw(i)
            .map_err(|e| corrupt(path, &format!("#{i}"), e.to_string()))?;
        let name = entry.name().to_string();
        let rel = match (safe_relative_path(&name), entry.enclosed_name()) {
            (Some(rel), Some(_)) => rel,
            _ => {
                return Err(HostError::UnsafeEntry {
                    path: path.to_path_buf(),
                    entry: name,
                });
            }
        };
        targets.push((name, rel, entry.is_dir()));
    }
    Ok(targets)
}

/// Reads every entry to its end (decompression and CRC checks) without writing anything, up to
/// [`MAX_UNPACKED_BYTES`] in all.
pub(crate) fn read_all<R: Read + Seek>(
    path: &Path,
    archive: &mut ZipArchive<R>,
) -> Result<(), HostError> {
    let mut total: u64 = 0;
    for (i, (name, _, is_dir)) in entry_targets(path, archive)?.into_iter().enumerate() {
        if is_dir {
            continue;
        }
        let entry = archive
            .by_index(i)
            .map_err(|e| corrupt(path, &name, e.to_string()))?;
        // The same cap as an extraction: what would be written is counted, not what is claimed.
        let room = MAX_UNPACKED_BYTES - total;
        let n = io::copy(&mut entry.take(room + 1), &mut io::sink())
            .map_err(|e| corrupt(path, &name, e.to_string()))?;
        total += n;
        if n > room {
            return Err(HostError::TooLarge {
                path: path.to_path_buf(),
                limit: MAX_UNPACKED_BYTES,
            });
        }
    }
    Ok(())
}

/// The most an archive may unpack to: 16 GiB of written bytes (a guard against zip bombs). It
/// is the cap of [`Fmu::open`](crate::Fmu::open), and the one to give [`extract`] and
/// [`Archive::extract`] unless a caller needs another.
pub const MAX_UNPACKED_BYTES: u64 = 16 << 30;

/// An opened zip archive, not yet extracted: opening it first lets a caller refuse a file that
/// is not a zip before it prepares the folder to extract into.
#[derive(Debug)]
pub struct Archive {
    path: PathBuf,
    zip: ZipArchive<File>,
}

impl Archive {
    /// Opens the zip archive `path`.
    ///
    /// # Errors
    /// [`HostError::NotFound`], [`HostError::Read`] (also for a folder) or
    /// [`HostError::NotZip`], naming `path`.
    pub fn open(path: &Path) -> Result<Archive, HostError> {
        Ok(Archive {
            path: path.to_path_buf(),
            zip: open_archive(path)?,
        })
    }

    /// Checks every entry name, then extracts every entry into `dir` (created as needed),
    /// refusing an archive that unpacks to more than `max_bytes` (counted as written, not as
    /// the archive claims; usually [`MAX_UNPACKED_BYTES`]).
    ///
    /// # Errors
    /// [`HostError::UnsafeEntry`] (before anything is written), [`HostError::CorruptZip`],
    /// [`HostError::TooLarge`] or [`HostError::Unpack`], naming the archive.
    pub fn extract(mut self, dir: &Path, max_bytes: u64) -> Result<(), HostError> {
        extract_all(&self.path, &mut self.zip, dir, max_bytes)
    }
}

/// Extracts the zip archive `zip_path` into `dest` (created as needed): every entry name is
/// checked first (no absolute path, drive or `..`, see [`safe_relative_path`]), and an archive
/// that unpacks to more than `max_bytes` is refused (usually [`MAX_UNPACKED_BYTES`]).
///
/// # Errors
/// As [`Archive::open`] and [`Archive::extract`].
pub fn extract(zip_path: &Path, dest: &Path, max_bytes: u64) -> Result<(), HostError> {
    Archive::open(zip_path)?.extract(dest, max_bytes)
}

/// `n` bytes for a message: in GiB when a whole number of them.
pub(crate) fn shown_bytes(n: u64) -> String {
    if n >= 1 << 30 && n.is_multiple_of(1 << 30) {
        format!("{} GiB", n >> 30)
    } else {
        format!("{n} bytes")
    }
}

/// Checks every entry name, then extracts all entries into `dir`, writing at most `max_bytes`.
pub(crate) fn extract_all<R: Read + Seek>(
    path: &Path,
    archive: &mut ZipArchive<R>,
    dir: &Path,
    max_bytes: u64,
) -> Result<(), HostError> {
    let targets = entry_targets(path, archive)?;
    let unpack = |target: &Path, source: io::Error| HostError::Unpack {
        path: path.to_path_buf(),
        dir: target.to_path_buf(),
        source,
    };
    let mut buf = vec![0u8; 64 * 1024];
    // The cap counts the bytes written, not the sizes the archive claims.
    let mut total: u64 = 0;
    for (i, (name, rel, is_dir)) in targets.into_iter().enumerate() {
        let target = dir.join(&rel);
        if is_dir || rel.as_os_str().is_empty() {
            std::fs::create_dir_all(&target).map_err(|e| unpack(&target, e))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(|e| unpack(parent, e))?;
        }
        let mut entry = archive
            .by_index(i)
            .map_err(|e| corrupt(path, &name, e.to_string()))?;
        let mut out = File::create(&target).map_err(|e| unpack(&target, e))?;
        loop {
            let n = match entry.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(corrupt(path, &name, e.to_string())),
            };
            total = total.saturating_add(n as u64);
            if total > max_bytes {
                return Err(HostError::TooLarge {
                    path: path.to_path_buf(),
                    limit: max_bytes,
                });
            }
            out.write_all(&buf[..n]).map_err(|e| unpack(&target, e))?;
        }
        out.flush().map_err(|e| unpack(&target, e))?;
    }
    Ok(())
}

/// A URI reference's path with its `%XX` escapes decoded (an FMU's `file:` URI, an SSP
/// `source`, which is an `xs:anyURI`); malformed escapes stay as they are, and bytes that are
/// not UTF-8 after decoding become U+FFFD.
pub fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let hex = |c: u8| char::from(c).to_digit(16);
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        match (
            b[i],
            b.get(i + 1).copied().and_then(hex),
            b.get(i + 2).copied().and_then(hex),
        ) {
            (b'%', Some(h), Some(l)) => {
                out.push((h * 16 + l) as u8);
                i += 3;
            }
            (c, _, _) => {
                out.push(c);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// `file://` URI of an absolute path: every byte outside `A-Z a-z 0-9 - . _ ~ /` is
/// percent-encoded (so space, `%`, `#`, `?` and non-ASCII are), no trailing slash.
pub(crate) fn file_uri(path: &Path) -> String {
    use std::fmt::Write as _;
    let bytes = path.as_os_str().as_encoded_bytes();
    let mut uri = String::with_capacity(bytes.len() + 8);
    uri.push_str("file://");
    if !bytes.starts_with(b"/") {
        uri.push('/');
    }
    for &b in bytes {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => {
                uri.push(char::from(b));
            }
            b'\\' if cfg!(windows) => uri.push('/'),
            _ => {
                let _ = write!(uri, "%{b:02X}");
            }
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_names_are_checked() {
        assert_eq!(
            safe_relative_path("binaries/linux64/a.so"),
            Some(PathBuf::from("binaries/linux64/a.so"))
        );
        assert_eq!(
            safe_relative_path("./resources/x.csv"),
            Some(PathBuf::from("resources/x.csv"))
        );
        assert_eq!(
            safe_relative_path("resources/"),
            Some(PathBuf::from("resources"))
        );
        assert_eq!(safe_relative_path("../evil"), None);
        assert_eq!(safe_relative_path("a/../../evil"), None);
        assert_eq!(safe_relative_path("a\\..\\evil"), None);
        assert_eq!(safe_relative_path("/etc/passwd"), None);
        assert_eq!(safe_relative_path("\\x"), None);
        assert_eq!(safe_relative_path("C:/x"), None);
    }

    #[test]
    fn uri_percent_encodes() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/100%/#?/é/resources")),
            "file:///tmp/a%20b/100%25/%23%3F/%C3%A9/resources"
        );
        assert_eq!(file_uri(Path::new("/x/y_z-1.2~")), "file:///x/y_z-1.2~");
    }

    #[test]
    fn percent_escapes_are_decoded() {
        assert_eq!(
            percent_decode("resources/my%20shapes.fmu"),
            "resources/my shapes.fmu"
        );
        assert_eq!(percent_decode("%C3%a9%2"), "é%2");
        assert_eq!(percent_decode("100%zz"), "100%zz");
        let encoded = file_uri(Path::new("/tmp/a b/100%/#?/é"));
        assert_eq!(
            percent_decode(encoded.strip_prefix("file://").unwrap()),
            "/tmp/a b/100%/#?/é"
        );
    }

    fn zip_of(entries: &[(&str, &[u8])]) -> Vec<u8> {
        let mut zip = zip::ZipWriter::new(io::Cursor::new(Vec::new()));
        for (name, bytes) in entries {
            zip.start_file(*name, zip::write::SimpleFileOptions::default())
                .unwrap();
            zip.write_all(bytes).unwrap();
        }
        zip.finish().unwrap().into_inner()
    }

    #[test]
    fn extraction_is_capped_and_checks_names() {
        let dir = UnpackedDir::create().unwrap();
        let zip_path = dir.path().join("a.zip");
        std::fs::write(&zip_path, zip_of(&[("a/x", b"12345"), ("y", b"6789")])).unwrap();
        // Exactly the cap is fine.
        extract(&zip_path, &dir.path().join("ok"), 9).unwrap();
        assert_eq!(std::fs::read(dir.path().join("ok/a/x")).unwrap(), b"12345");
        assert_eq!(std::fs::read(dir.path().join("ok/y")).unwrap(), b"6789");
        // One byte less is refused, naming the archive and the limit.
        let e = extract(&zip_path, &dir.path().join("no"), 8).unwrap_err();
        assert!(matches!(e, HostError::TooLarge { .. }), "{e:?}");
        let m = e.to_string();
        assert!(
            m.contains("a.zip") && m.contains("more than 8 bytes"),
            "{m}"
        );
        assert_eq!(shown_bytes(MAX_UNPACKED_BYTES), "16 GiB");
        // An unsafe name is refused before anything is written.
        std::fs::write(&zip_path, zip_of(&[("fine", b"1"), ("../evil", b"2")])).unwrap();
        let e = extract(&zip_path, &dir.path().join("bad"), MAX_UNPACKED_BYTES).unwrap_err();
        assert!(matches!(e, HostError::UnsafeEntry { .. }), "{e:?}");
        assert!(!dir.path().join("bad").exists());
    }

    #[test]
    fn unpacked_dir_is_unique_and_removed() {
        let a = UnpackedDir::create().unwrap();
        let b = UnpackedDir::create().unwrap();
        assert_ne!(a.path(), b.path());
        assert!(a.path().is_absolute());
        std::fs::write(a.path().join("f"), b"x").unwrap();
        let pa = a.path().to_path_buf();
        drop(a);
        assert!(!pa.exists());
        assert!(b.path().is_dir());
    }
}
