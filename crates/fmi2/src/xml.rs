//! The one XML writer of the workspace (modelDescription.xml here, SSP and OSP system files in
//! the engine): quick-xml's indenting writer into memory, every element on its own line, two
//! spaces a level. Attribute values go through quick-xml's escaping and nothing else.

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};

/// An XML document being written, with its UTF-8 declaration.
pub struct XmlWriter(Writer<Vec<u8>>);

impl Default for XmlWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl XmlWriter {
    /// A document with its declaration.
    pub fn new() -> Self {
        let mut x = XmlWriter(Writer::new_with_indent(Vec::new(), b' ', 2));
        x.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
        x
    }

    /// Any event.
    pub fn event<'e>(&mut self, event: impl Into<Event<'e>>) {
        self.0
            .write_event(event)
            .expect("writing into memory cannot fail");
    }

    /// A start tag.
    pub fn start(&mut self, e: BytesStart<'_>) {
        self.event(Event::Start(e));
    }

    /// An empty element.
    pub fn empty(&mut self, e: BytesStart<'_>) {
        self.event(Event::Empty(e));
    }

    /// An end tag.
    pub fn end(&mut self, name: &str) {
        self.event(Event::End(BytesEnd::new(name)));
    }

    /// `<parent><child/></parent>` on one line.
    pub fn inline(&mut self, parent: BytesStart<'_>, child: BytesStart<'_>) {
        let name = String::from_utf8_lossy(parent.name().as_ref()).into_owned();
        self.start(parent);
        // After text the writer breaks no line; empty text writes nothing.
        self.event(Event::Text(BytesText::new("")));
        self.empty(child);
        self.event(Event::Text(BytesText::new("")));
        self.end(&name);
    }

    /// `<name>text</name>` on one line.
    pub fn text_element(&mut self, name: &str, text: &str) {
        self.start(BytesStart::new(name));
        self.event(Event::Text(BytesText::new(text)));
        self.end(name);
    }

    /// The document, ending with a line break.
    pub fn finish(mut self) -> String {
        self.event(Event::Text(BytesText::new("\n")));
        String::from_utf8(self.0.into_inner()).expect("UTF-8 in, UTF-8 out")
    }
}
