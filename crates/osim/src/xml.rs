//! A small, located XML element tree.
//!
//! OpenSim documents are read in two steps: bytes → this tree (every element knows its line and
//! column), then tree → typed model. The tree step is deliberately lenient about element *names*:
//! OpenSim writes tags such as `<HuntCrossleyForce::ContactParametersSet>` that a strict XML parser
//! rejects, so names are taken as raw text. Everything else (nesting, entities, truncation) is
//! checked strictly and reported with a position.

use std::fmt;
use std::path::{Path, PathBuf};

use quick_xml::events::Event;
use quick_xml::Reader;

/// Line and column (both 1-based) of something in a source file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
pub struct Pos {
    /// 1-based line.
    pub line: u32,
    /// 1-based column, in bytes.
    pub col: u32,
}

impl fmt::Display for Pos {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.col)
    }
}

/// One XML element: its tag, attributes, text content and child elements, with its position.
#[derive(Clone, Debug, PartialEq)]
pub struct Element {
    /// The tag exactly as written (may contain `::`).
    pub name: String,
    /// Attributes in document order, values unescaped.
    pub attributes: Vec<(String, String)>,
    /// Concatenated, unescaped character data directly inside this element (not trimmed).
    pub text: String,
    /// Child elements in document order.
    pub children: Vec<Element>,
    /// Where the start tag begins.
    pub pos: Pos,
}

impl Element {
    /// A new element with no attributes, text or children (used by document upgrades).
    pub fn new(name: impl Into<String>, pos: Pos) -> Self {
        Element {
            name: name.into(),
            attributes: Vec::new(),
            text: String::new(),
            children: Vec::new(),
            pos,
        }
    }

    /// A new element holding only text, e.g. `<mass>1.5</mass>`.
    pub fn with_text(name: impl Into<String>, text: impl Into<String>, pos: Pos) -> Self {
        let mut e = Element::new(name, pos);
        e.text = text.into();
        e
    }

    /// The value of attribute `key`, if present.
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// Sets (or replaces) attribute `key`.
    pub fn set_attr(&mut self, key: &str, value: impl Into<String>) {
        let value = value.into();
        match self.attributes.iter_mut().find(|(k, _)| k == key) {
            Some(slot) => slot.1 = value,
            None => self.attributes.push((key.to_string(), value)),
        }
    }

    /// The `name` attribute, or `""`.
    pub fn name_attr(&self) -> &str {
        self.attr("name").unwrap_or("")
    }

    /// The first child element with tag `tag`.
    pub fn child(&self, tag: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == tag)
    }

    /// Mutable access to the first child element with tag `tag`.
    pub fn child_mut(&mut self, tag: &str) -> Option<&mut Element> {
        self.children.iter_mut().find(|c| c.name == tag)
    }

    /// All child elements with tag `tag`.
    pub fn children_named<'a>(&'a self, tag: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == tag)
    }

    /// The trimmed text of child `tag`, if that child exists.
    pub fn child_text(&self, tag: &str) -> Option<&str> {
        self.child(tag).map(|c| c.text.trim())
    }

    /// Removes and returns the first child with tag `tag`.
    pub fn take_child(&mut self, tag: &str) -> Option<Element> {
        let i = self.children.iter().position(|c| c.name == tag)?;
        Some(self.children.remove(i))
    }

    /// Depth-first search for the first descendant (not self) satisfying `pred`.
    pub fn find_descendant(&self, pred: &dyn Fn(&Element) -> bool) -> Option<&Element> {
        for c in &self.children {
            if pred(c) {
                return Some(c);
            }
            if let Some(d) = c.find_descendant(pred) {
                return Some(d);
            }
        }
        None
    }
}

/// A parsed XML document: its root element and where it came from.
#[derive(Clone, Debug)]
pub struct Document {
    /// The file the document was read from (or a label such as `<string>`).
    pub file: PathBuf,
    /// The root element.
    pub root: Element,
}

/// A malformed XML document, located.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{pos}: malformed XML: {message}")]
pub struct XmlError {
    /// The file being read.
    pub file: String,
    /// Where the problem was found.
    pub pos: Pos,
    /// What is wrong.
    pub message: String,
}

/// Maps byte offsets of a source text to line/column positions.
struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    fn new(text: &[u8]) -> Self {
        let mut starts = vec![0];
        starts.extend(
            text.iter()
                .enumerate()
                .filter(|(_, &b)| b == b'\n')
                .map(|(i, _)| i + 1),
        );
        LineIndex { starts }
    }

    fn pos(&self, offset: usize) -> Pos {
        let line = match self.starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        Pos {
            line: (line + 1) as u32,
            col: (offset - self.starts[line] + 1) as u32,
        }
    }
}

/// Deepest element nesting accepted. Real OpenSim models nest about 12 levels; the cap keeps
/// hostile input from overflowing the stack in the tree's recursive `Drop` and `Clone`.
pub const MAX_DEPTH: usize = 256;

/// Parses `text` (the contents of `file`) into a [`Document`].
///
/// Errors: invalid XML, mismatched or unclosed tags (including a truncated file), no root
/// element, nesting deeper than [`MAX_DEPTH`], or bytes that are not UTF-8. Each error carries the position.
pub fn parse(text: &[u8], file: &Path) -> Result<Document, XmlError> {
    let index = LineIndex::new(text);
    let file_label = file.display().to_string();
    let err = |offset: usize, message: String| XmlError {
        file: file_label.clone(),
        pos: index.pos(offset.min(text.len())),
        message,
    };

    let mut reader = Reader::from_reader(text);
    let config = reader.config_mut();
    config.trim_text(false);
    config.check_end_names = true;
    config.expand_empty_elements = false;

    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    let mut buf = Vec::new();
    loop {
        let start = reader.buffer_position() as usize;
        let event = reader
            .read_event_into(&mut buf)
            .map_err(|e| err(reader.error_position() as usize, e.to_string()))?;
        // quick-xml reports the position after any leading whitespace text; point at the '<'.
        let tag_offset = text[start..]
            .iter()
            .position(|&b| b == b'<')
            .map_or(start, |p| start + p);
        match event {
            Event::Start(ref s) | Event::Empty(ref s) => {
                let name = std::str::from_utf8(s.name().as_ref())
                    .map_err(|_| err(tag_offset, "element name is not UTF-8".into()))?
                    .to_string();
                let mut el = Element::new(name, index.pos(tag_offset));
                for a in s.attributes() {
                    let a = a.map_err(|e| err(tag_offset, format!("bad attribute: {e}")))?;
                    let key = std::str::from_utf8(a.key.as_ref())
                        .map_err(|_| err(tag_offset, "attribute name is not UTF-8".into()))?
                        .to_string();
                    let value = a
                        .unescape_value()
                        .map_err(|e| err(tag_offset, format!("bad attribute value: {e}")))?
                        .into_owned();
                    el.attributes.push((key, value));
                }
                if matches!(event, Event::Empty(_)) {
                    attach(&mut stack, &mut root, el).map_err(|m| err(tag_offset, m))?;
                } else {
                    if stack.len() >= MAX_DEPTH {
                        return Err(err(
                            tag_offset,
                            format!("elements nested deeper than {MAX_DEPTH} levels"),
                        ));
                    }
                    stack.push(el);
                }
            }
            Event::End(_) => {
                let el = stack
                    .pop()
                    .ok_or_else(|| err(tag_offset, "unexpected end tag".into()))?;
                attach(&mut stack, &mut root, el).map_err(|m| err(tag_offset, m))?;
            }
            Event::Text(t) => {
                let s = t
                    .unescape()
                    .map_err(|e| err(start, format!("bad text: {e}")))?;
                match stack.last_mut() {
                    Some(top) => top.text.push_str(&s),
                    None if s.trim().is_empty() => {}
                    None => return Err(err(start, "text outside the root element".into())),
                }
            }
            Event::CData(c) => {
                let s =
                    std::str::from_utf8(&c).map_err(|_| err(start, "CDATA is not UTF-8".into()))?;
                if let Some(top) = stack.last_mut() {
                    top.text.push_str(s);
                }
            }
            Event::Eof => break,
            // Declarations, comments, processing instructions and doctypes carry no model data.
            _ => {}
        }
        buf.clear();
    }
    if let Some(open) = stack.last() {
        return Err(err(
            text.len(),
            format!(
                "file ends inside <{}> opened at {} (truncated file?)",
                open.name, open.pos
            ),
        ));
    }
    let root = root.ok_or_else(|| err(0, "no root element".into()))?;
    Ok(Document {
        file: file.to_path_buf(),
        root,
    })
}

fn attach(stack: &mut [Element], root: &mut Option<Element>, el: Element) -> Result<(), String> {
    match stack.last_mut() {
        Some(parent) => {
            parent.children.push(el);
            Ok(())
        }
        None if root.is_none() => {
            *root = Some(el);
            Ok(())
        }
        None => Err(format!("second root element <{}>", el.name)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Result<Document, XmlError> {
        parse(s.as_bytes(), Path::new("t.osim"))
    }

    #[test]
    fn tags_with_double_colons_load() {
        let d = p("<a>\n  <HuntCrossleyForce::ContactParametersSet name=\"x\">\n  </HuntCrossleyForce::ContactParametersSet>\n</a>").unwrap();
        let c = &d.root.children[0];
        assert_eq!(c.name, "HuntCrossleyForce::ContactParametersSet");
        assert_eq!(c.attr("name"), Some("x"));
        assert_eq!(c.pos, Pos { line: 2, col: 3 });
    }

    #[test]
    fn truncated_file_is_located_error() {
        let e = p("<a>\n<b>1</b>\n<c>").unwrap_err();
        assert!(e.message.contains("truncated"), "{e}");
        assert!(e.to_string().starts_with("t.osim:3:"), "{e}");
    }

    #[test]
    fn mismatched_end_tag_is_error() {
        let e = p("<a><b></c></a>").unwrap_err();
        assert_eq!(e.pos.line, 1);
    }

    #[test]
    fn absurdly_deep_nesting_is_an_error_not_a_stack_overflow() {
        let deep = "<a>".repeat(100_000);
        let e = p(&deep).unwrap_err();
        assert!(e.message.contains("nested deeper"), "{e}");
    }

    #[test]
    fn text_and_entities() {
        let d = p("<a><m> 1 &amp; 2 </m></a>").unwrap();
        assert_eq!(d.root.child_text("m"), Some("1 & 2"));
    }
}
