//! A minimal element tree read with quick-xml: element names, attributes and children, nothing
//! else (text, comments, processing instructions and the document type are skipped). Enough for
//! URDF, whose content is all in attributes.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// One XML element: its name as written (with any namespace prefix), its attributes in document
/// order (values unescaped) and its child elements.
#[derive(Clone, Debug, Default)]
pub(crate) struct Element {
    pub(crate) name: String,
    pub(crate) attributes: Vec<(String, String)>,
    pub(crate) children: Vec<Element>,
    /// Line (1-based) of the element's start tag, for error messages.
    pub(crate) line: usize,
}

impl Element {
    /// The value of attribute `key`, if present.
    pub(crate) fn attribute(&self, key: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// The first child element called `name`.
    pub(crate) fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// The child elements called `name`, in document order.
    pub(crate) fn children_named<'a>(
        &'a self,
        name: &'a str,
    ) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

/// Line number (1-based) of byte offset `pos` of `text`.
fn line_of(text: &str, pos: usize) -> usize {
    Lines::default().at(text, pos)
}

/// Line numbers of increasing byte offsets, counted incrementally (linear in the text's size).
#[derive(Default)]
struct Lines {
    pos: usize,
    newlines: usize,
}

impl Lines {
    /// The line of byte offset `pos`; offsets must not decrease between calls.
    fn at(&mut self, text: &str, pos: usize) -> usize {
        let pos = pos.min(text.len()).max(self.pos);
        self.newlines += text.as_bytes()[self.pos..pos]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.pos = pos;
        1 + self.newlines
    }
}

fn element(reader: &Reader<&[u8]>, start: &BytesStart<'_>, line: usize) -> Result<Element, String> {
    let name = String::from_utf8_lossy(start.name().as_ref()).into_owned();
    let mut attributes = Vec::new();
    for a in start.attributes() {
        let a = a.map_err(|e| format!("line {line}: bad attribute in <{name}>: {e}"))?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value = a
            .decode_and_unescape_value(reader.decoder())
            .map_err(|e| format!("line {line}: bad value of {key} in <{name}>: {e}"))?;
        attributes.push((key, value.into_owned()));
    }
    Ok(Element {
        name,
        attributes,
        children: Vec::new(),
        line,
    })
}

/// Parses `text` and returns its root element. Errors (with a line number) on malformed XML:
/// unclosed or mismatched tags, bad attributes, no root element, or text after it.
pub(crate) fn parse(text: &str) -> Result<Element, String> {
    let mut reader = Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    let mut lines = Lines::default();
    loop {
        // The line of the event starting at this offset (an element's '<').
        let line = lines.at(text, reader.buffer_position() as usize);
        let event = reader.read_event().map_err(|e| {
            let at = reader.error_position() as usize;
            format!("malformed XML at line {}: {e}", line_of(text, at))
        })?;
        match event {
            Event::Start(s) | Event::Empty(s) if root.is_some() => {
                return Err(format!(
                    "line {line}: element <{}> after the root element",
                    String::from_utf8_lossy(s.name().as_ref())
                ));
            }
            Event::Start(s) => stack.push(element(&reader, &s, line)?),
            Event::Empty(s) => {
                let e = element(&reader, &s, line)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(e),
                    None => root = Some(e),
                }
            }
            Event::End(_) => {
                let done = stack
                    .pop()
                    .ok_or_else(|| format!("line {line}: unmatched end tag"))?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(done),
                    None => root = Some(done),
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        return Err(format!(
            "malformed XML: <{}> opened at line {} is never closed",
            open.name, open.line
        ));
    }
    root.ok_or_else(|| "the document holds no XML element".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_elements_attributes_and_children() {
        let doc = "<?xml version=\"1.0\"?>\n<!-- a comment -->\n<robot name=\"r&amp;d\">\n \
                   <link name='a'><visual><geometry><mesh/></geometry></visual></link>\n \
                   text <![CDATA[ <x> ]]> <joint name=\"j\" type=\"fixed\"/>\n</robot>";
        let root = parse(doc).unwrap();
        assert_eq!(root.name, "robot");
        assert_eq!(root.attribute("name"), Some("r&d"));
        assert_eq!(root.line, 3);
        assert_eq!(root.children.len(), 2);
        let link = root.child("link").unwrap();
        assert_eq!(link.attribute("name"), Some("a"));
        assert_eq!(link.line, 4);
        assert!(link.child("visual").unwrap().child("geometry").is_some());
        assert_eq!(root.children_named("joint").count(), 1);
        assert_eq!(root.child("joint").unwrap().line, 5);
        assert_eq!(root.attribute("missing"), None);
    }

    #[test]
    fn malformed_documents_are_errors_with_a_line() {
        let e = parse("<robot>\n<link name='a'>\n</robot>").unwrap_err();
        assert!(e.contains("line"), "{e}");
        let e = parse("<robot>\n<link name='a'>").unwrap_err();
        assert!(e.contains("never closed") && e.contains("line 2"), "{e}");
        assert!(parse("").unwrap_err().contains("no XML element"));
        assert!(parse("<a/><b/>").unwrap_err().contains("after the root"));
        assert!(parse("<a x='1' x='2'/>").is_err());
    }
}
