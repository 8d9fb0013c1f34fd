//! The XML scanner of the SSD and SSV readers: elements by local name, with their lines.

use super::SspError;
use quick_xml::events::{BytesStart, Event};
use std::collections::BTreeMap;

/// The line of byte `offset` of `text`.
fn line_at(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// The line where the tag just read starts: its `<` is the last one before the reader's position
/// (`<` cannot appear unescaped inside a tag).
fn tag_line(text: &str, reader: &quick_xml::Reader<&[u8]>) -> usize {
    let end = usize::try_from(reader.buffer_position())
        .unwrap_or(usize::MAX)
        .min(text.len());
    let start = text.as_bytes()[..end]
        .iter()
        .rposition(|&b| b == b'<')
        .unwrap_or(0);
    line_at(text, start)
}

fn local(name: &[u8]) -> String {
    let n = match name.iter().position(|&b| b == b':') {
        Some(i) => &name[i + 1..],
        None => name,
    };
    String::from_utf8_lossy(n).into_owned()
}

/// One step of [`Tags`]: an element opened (with its attributes by local name, its parent's
/// local name and its line; `empty` for `<x/>`), or the element `name` closed.
pub(super) enum Tag {
    Open {
        name: String,
        parent: String,
        attrs: BTreeMap<String, String>,
        empty: bool,
        line: usize,
    },
    Close(String),
}

/// The elements of an XML text by local name, with the open ones on a stack: an unclosed element
/// at the end, like malformed XML, is an error with its line.
pub(super) struct Tags<'a> {
    reader: quick_xml::Reader<&'a [u8]>,
    text: &'a str,
    file: &'a str,
    stack: Vec<String>,
}

impl<'a> Tags<'a> {
    pub(super) fn new(text: &'a str, file: &'a str) -> Self {
        let mut reader = quick_xml::Reader::from_str(text);
        reader.config_mut().trim_text(true);
        Tags {
            reader,
            text,
            file,
            stack: Vec::new(),
        }
    }

    /// The next element event, `None` at the end.
    pub(super) fn next(&mut self) -> Result<Option<Tag>, SspError> {
        loop {
            let event = self.reader.read_event().map_err(|e| {
                let at = usize::try_from(self.reader.error_position()).unwrap_or(usize::MAX);
                SspError::at(
                    self.file,
                    line_at(self.text, at),
                    format!("malformed XML: {e}"),
                )
            })?;
            let line = tag_line(self.text, &self.reader);
            let (e, empty) = match event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(_) => return Ok(Some(Tag::Close(self.stack.pop().unwrap_or_default()))),
                Event::Eof => {
                    return match self.stack.last() {
                        Some(open) => Err(SspError::at(
                            self.file,
                            line_at(self.text, self.text.len()),
                            format!("malformed XML: <{open}> is not closed"),
                        )),
                        None => Ok(None),
                    };
                }
                _ => continue,
            };
            let name = local(e.name().as_ref());
            let attrs = attributes(&e, self.file, line)?;
            let parent = self.stack.last().cloned().unwrap_or_default();
            if !empty {
                self.stack.push(name.clone());
            }
            return Ok(Some(Tag::Open {
                name,
                parent,
                attrs,
                empty,
                line,
            }));
        }
    }

    /// Whether an element of this name is open (an ancestor of the next one).
    pub(super) fn inside(&self, name: &str) -> bool {
        self.stack.iter().any(|s| s == name)
    }
}

/// The attributes of `e` by local name.
fn attributes(
    e: &BytesStart<'_>,
    file: &str,
    line: usize,
) -> Result<BTreeMap<String, String>, SspError> {
    let mut out = BTreeMap::new();
    for a in e.attributes() {
        let a = a.map_err(|err| SspError::at(file, line, format!("bad attribute: {err}")))?;
        let key = local(a.key.as_ref());
        let value = a
            .unescape_value()
            .map_err(|err| SspError::at(file, line, format!("bad attribute '{key}': {err}")))?
            .into_owned();
        out.insert(key, value);
    }
    Ok(out)
}

/// A finite number attribute.
pub(super) fn number(
    attrs: &BTreeMap<String, String>,
    key: &str,
    element: &str,
    file: &str,
    line: usize,
) -> Result<Option<f64>, SspError> {
    match attrs.get(key) {
        None => Ok(None),
        Some(s) => match s.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(Some(x)),
            _ => Err(SspError::at(
                file,
                line,
                format!("{element} {key}=\"{s}\" is not a finite number"),
            )),
        },
    }
}

pub(super) fn required(
    attrs: &BTreeMap<String, String>,
    key: &str,
    element: &str,
    file: &str,
    line: usize,
) -> Result<String, SspError> {
    attrs
        .get(key)
        .cloned()
        .ok_or_else(|| SspError::at(file, line, format!("{element} has no '{key}' attribute")))
}
