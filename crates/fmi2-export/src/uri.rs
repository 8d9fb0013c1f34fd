//! Turning `fmuResourceLocation` (a URI, not a path) into the path of the `resources/` folder.
//!
//! Accepted, as seen from FMPy, libcosim and Windows tools:
//! * `file:///abs/path`, `file:/abs/path`, `file://localhost/abs/path` (scheme and host are
//!   case-insensitive);
//! * percent-encoding (`%20`, `%C3%A9`, ...), decoded bytewise; a malformed escape is kept
//!   literally;
//! * a trailing slash;
//! * `file:///C:/dir` on Windows (the slash before the drive letter is dropped);
//! * a bare absolute path (`/abs/path`), taken verbatim (some sloppy importers pass one).
//!
//! Rejected (`None`): an empty string, another scheme (`http:`...), another host
//! (`file://server/share`), a relative path (`file:dir`), and a decoded NUL byte. A query or
//! fragment (`?`, `#`) ends the path, as in any URI.

use std::path::PathBuf;

/// The local path a resource-location URI names, or `None` if it names none (see the module
/// docs for the accepted forms). The path is not checked for existence.
pub fn resource_uri_to_path(uri: &str) -> Option<PathBuf> {
    let uri = uri.trim();
    if uri.is_empty() {
        return None;
    }
    if uri.starts_with('/') && !uri.starts_with("//") {
        return finish(uri.as_bytes().to_vec());
    }
    let (scheme, rest) = uri.split_once(':')?;
    if !scheme.eq_ignore_ascii_case("file") {
        return None;
    }
    let rest = rest.split(['?', '#']).next().unwrap_or("");
    let path = if let Some(after) = rest.strip_prefix("//") {
        let (host, path) = match after.find('/') {
            Some(i) => after.split_at(i),
            None => (after, ""),
        };
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        path
    } else {
        rest
    };
    if !path.starts_with('/') {
        return None;
    }
    finish(percent_decode(path))
}

/// Drops trailing slashes (not the root), the Windows drive-letter slash, and builds the path.
fn finish(mut bytes: Vec<u8>) -> Option<PathBuf> {
    if bytes.contains(&0) {
        return None;
    }
    while bytes.len() > 1 && bytes.last() == Some(&b'/') {
        bytes.pop();
    }
    if cfg!(windows) && bytes.len() >= 3 && bytes[0] == b'/' && bytes[2] == b':' {
        bytes.remove(0);
    }
    bytes_to_path(bytes)
}

#[cfg(unix)]
fn bytes_to_path(bytes: Vec<u8>) -> Option<PathBuf> {
    use std::os::unix::ffi::OsStringExt;
    Some(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
}

#[cfg(not(unix))]
fn bytes_to_path(bytes: Vec<u8>) -> Option<PathBuf> {
    String::from_utf8(bytes).ok().map(PathBuf::from)
}

fn percent_decode(s: &str) -> Vec<u8> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%'
            && i + 2 < b.len()
            && let (Some(hi), Some(lo)) = (hex(b[i + 1]), hex(b[i + 2]))
        {
            out.push(hi << 4 | lo);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    out
}

fn hex(c: u8) -> Option<u8> {
    match c {
        b'0'..=b'9' => Some(c - b'0'),
        b'a'..=b'f' => Some(c - b'a' + 10),
        b'A'..=b'F' => Some(c - b'A' + 10),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Option<PathBuf> {
        resource_uri_to_path(s)
    }

    #[test]
    fn triple_slash_single_slash_and_localhost() {
        let want = Some(PathBuf::from("/tmp/fmu/resources"));
        assert_eq!(p("file:///tmp/fmu/resources"), want);
        assert_eq!(p("file:/tmp/fmu/resources"), want);
        assert_eq!(p("file://localhost/tmp/fmu/resources"), want);
        assert_eq!(p("FILE://LocalHost/tmp/fmu/resources"), want);
        assert_eq!(p("  file:///tmp/fmu/resources \n"), want);
    }

    #[test]
    fn trailing_slashes_are_tolerated() {
        let want = Some(PathBuf::from("/tmp/fmu/resources"));
        assert_eq!(p("file:///tmp/fmu/resources/"), want);
        assert_eq!(p("file:///tmp/fmu/resources//"), want);
        assert_eq!(p("file:///"), Some(PathBuf::from("/")));
    }

    #[test]
    fn percent_decoding() {
        assert_eq!(
            p("file:///tmp/my%20fmu/res%25ources"),
            Some(PathBuf::from("/tmp/my fmu/res%ources"))
        );
        assert_eq!(
            p("file:///tmp/caf%C3%A9"),
            Some(PathBuf::from("/tmp/caf\u{e9}"))
        );
        assert_eq!(
            p("file:///tmp/caf%c3%a9"),
            Some(PathBuf::from("/tmp/caf\u{e9}"))
        );
        // Malformed escapes are kept literally.
        assert_eq!(
            p("file:///tmp/a%zzb%4"),
            Some(PathBuf::from("/tmp/a%zzb%4"))
        );
        assert_eq!(p("file:///tmp/a%"), Some(PathBuf::from("/tmp/a%")));
        // Encoded slash decodes to a slash; encoded NUL is rejected.
        assert_eq!(p("file:///tmp%2Fx"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(p("file:///tmp/%00x"), None);
    }

    #[test]
    fn query_and_fragment_end_the_path() {
        assert_eq!(p("file:///tmp/res?x=1"), Some(PathBuf::from("/tmp/res")));
        assert_eq!(p("file:///tmp/res#frag"), Some(PathBuf::from("/tmp/res")));
        assert_eq!(p("file:///tmp/a%23b"), Some(PathBuf::from("/tmp/a#b")));
    }

    #[test]
    fn bare_absolute_path() {
        assert_eq!(
            p("/tmp/fmu/resources/"),
            Some(PathBuf::from("/tmp/fmu/resources"))
        );
    }

    #[test]
    fn rejected_forms() {
        assert_eq!(p(""), None);
        assert_eq!(p("   "), None);
        assert_eq!(p("http://example.invalid/resources"), None);
        assert_eq!(p("file://server/share/resources"), None);
        assert_eq!(p("file:relative/resources"), None);
        assert_eq!(p("file://"), None);
        assert_eq!(p("file:"), None);
        assert_eq!(p("resources"), None);
        assert_eq!(p("//server/share"), None);
    }

    #[cfg(unix)]
    #[test]
    fn non_utf8_bytes_survive_on_unix() {
        use std::os::unix::ffi::OsStrExt;
        let path = p("file:///tmp/%FF").unwrap();
        assert_eq!(path.as_os_str().as_bytes(), b"/tmp/\xff");
    }
}
