//! A small read-only XML tree, enough for `modelDescription.xml` and SSP files.
//!
//! Both formats are small, so reading them whole into a tree keeps the
//! parsers in [`crate::fmi::model_description`] and [`crate::ssp`] simple
//! and lets their error messages name the line of the offending element.

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

/// One XML element with its attributes and child elements (text is dropped).
#[derive(Debug, Clone)]
pub struct Element {
    /// The qualified name as written, e.g. `ssd:Component`.
    pub name: String,
    /// Attributes in document order, values unescaped.
    pub attributes: Vec<(String, String)>,
    /// Child elements in document order.
    pub children: Vec<Element>,
    /// 1-based line of the start tag in the source text.
    pub line: usize,
}

impl Element {
    /// The name without its namespace prefix (`Component` for `ssd:Component`).
    pub fn local_name(&self) -> &str {
        self.name.rsplit(':').next().unwrap_or(&self.name)
    }

    /// The value of an attribute, by exact name.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// The first child with the given local name.
    pub fn child(&self, local: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.local_name() == local)
    }

    /// All children with the given local name.
    pub fn children_named<'a>(&'a self, local: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children
            .iter()
            .filter(move |c| c.local_name() == local)
    }

    /// Every descendant (depth first, document order) with the given local name.
    pub fn descendants_named<'a>(&'a self, local: &str) -> Vec<&'a Element> {
        let mut found = Vec::new();
        for c in &self.children {
            if c.local_name() == local {
                found.push(c);
            }
            found.extend(c.descendants_named(local));
        }
        found
    }
}

/// Parses a whole document and returns its root element.
///
/// The error is a human-readable message with the line number.
pub fn parse(text: &str) -> Result<Element, String> {
    let mut reader = Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    // `pos` is where the reader stood before the event, which may be before
    // skipped whitespace: count lines up to the next '<'. Positions only grow,
    // so lines are counted from the last tag on (linear in the document, not
    // quadratic: a third-party modelDescription.xml can have 10^5 variables).
    let mut counted = (0usize, 1usize); // (byte offset, line number there)
    let mut line_at = |pos: usize| {
        let pos = pos.min(text.len());
        let tag = text[pos..].find('<').map_or(pos, |i| pos + i);
        let (from, line) = if tag >= counted.0 { counted } else { (0, 1) };
        let line = line + count_newlines(&text.as_bytes()[from..tag]);
        counted = (tag, line);
        line
    };
    loop {
        let pos = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = reader
            .read_event()
            .map_err(|e| format!("line {}: {e}", line_at(pos)))?;
        match event {
            Event::Start(start) => stack.push(element(&start, line_at(pos))?),
            Event::Empty(start) => {
                let el = element(&start, line_at(pos))?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(el),
                    None if root.is_none() => root = Some(el),
                    None => return Err(format!("line {}: a second root element", el.line)),
                }
            }
            Event::End(_) => {
                let el = stack
                    .pop()
                    .ok_or_else(|| format!("line {}: unexpected end tag", line_at(pos)))?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(el),
                    None if root.is_none() => root = Some(el),
                    None => return Err(format!("line {}: a second root element", el.line)),
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        return Err(format!(
            "the document ends before <{}> (line {}) is closed",
            open.name, open.line
        ));
    }
    root.ok_or_else(|| "the document has no root element".to_string())
}

fn count_newlines(bytes: &[u8]) -> usize {
    bytes.iter().filter(|&&b| b == b'\n').count()
}

fn element(start: &BytesStart<'_>, line: usize) -> Result<Element, String> {
    let name = String::from_utf8_lossy(start.name().as_ref()).into_owned();
    let mut attributes = Vec::new();
    for attr in start.attributes() {
        let attr = attr.map_err(|e| format!("line {line}: bad attribute in <{name}>: {e}"))?;
        let key = String::from_utf8_lossy(attr.key.as_ref()).into_owned();
        let value = attr
            .unescape_value()
            .map_err(|e| format!("line {line}: bad value of {key} in <{name}>: {e}"))?
            .into_owned();
        attributes.push((key, value));
    }
    Ok(Element {
        name,
        attributes,
        children: Vec::new(),
        line,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tree_with_prefixes_lines_and_entities() {
        let doc = "<?xml version=\"1.0\"?>\n<a:Root x=\"1 &amp; 2\">\n  <a:Child/>\n  <b:Other><Leaf k=\"v\"/></b:Other>\n</a:Root>\n";
        let root = parse(doc).unwrap();
        assert_eq!(root.local_name(), "Root");
        assert_eq!(root.name, "a:Root");
        assert_eq!(root.attr("x"), Some("1 & 2"));
        assert_eq!(root.line, 2);
        assert_eq!(root.children.len(), 2);
        assert_eq!(root.child("Other").unwrap().line, 4);
        assert_eq!(root.descendants_named("Leaf")[0].attr("k"), Some("v"));
    }

    #[test]
    fn every_element_gets_its_line_in_a_large_document() {
        // 20,000 variables, one per line after a two-line head, some lines with two tags:
        // line k + 3 holds variable k (counted independently with str::lines).
        let mut doc = String::from("<?xml version=\"1.0\"?>\n<Root>\n");
        for k in 0..20_000 {
            if k % 7 == 0 {
                doc.push_str(&format!("  <V i=\"{k}\"><W/></V>\n"));
            } else {
                doc.push_str(&format!("  <V i=\"{k}\"/>\n"));
            }
        }
        doc.push_str("</Root>\n");
        let root = parse(&doc).unwrap();
        let lines: Vec<&str> = doc.lines().collect();
        for v in &root.children {
            let i = v.attr("i").unwrap();
            assert!(
                lines[v.line - 1].contains(&format!("i=\"{i}\"")),
                "variable {i} at line {}",
                v.line
            );
            for w in &v.children {
                assert_eq!(w.line, v.line);
            }
        }
        assert_eq!(root.children.len(), 20_000);
        // An error after a long document still names its line.
        let bad = format!(
            "{}<V i=\"x\" i=\"y\"/>\n</Root>\n",
            &doc[..doc.len() - "</Root>\n".len()]
        );
        let err = parse(&bad).unwrap_err();
        assert!(err.starts_with("line 20003:"), "{err}");
    }

    #[test]
    fn unclosed_element_is_reported() {
        let err = parse("<a><b></b>").unwrap_err();
        assert!(err.contains("<a>"), "{err}");
    }
}
