//! A small element tree over `quick-xml`, for the SSP files and the FMUs' unit
//! definitions: elements by local name (the prefix dropped, so that any prefix bound to
//! the SSP namespaces reads), attributes unescaped, and the line of each element for the
//! error messages. The files are a few kilobytes; a tree is simpler to walk than events.

use quick_xml::events::{BytesStart, Event};

#[derive(Debug, Clone)]
pub(crate) struct Node {
    /// The local name (`Component` for `ssd:Component`).
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Node>,
    /// 1-based line of the start tag.
    pub line: usize,
}

impl Node {
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    pub fn child(&self, name: &str) -> Option<&Node> {
        self.children.iter().find(|c| c.name == name)
    }

    pub fn all<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Node> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

fn local(q: &str) -> String {
    match q.rsplit_once(':') {
        Some((_, l)) => l.to_owned(),
        None => q.to_owned(),
    }
}

fn node(e: &BytesStart, line: usize) -> Result<Node, String> {
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|e| format!("line {line}: {e}"))?;
        let key: String = a.key.as_ref().to_owned();
        if key.starts_with("xmlns") {
            continue;
        }
        let value = a
            .normalized_value(quick_xml::XmlVersion::Explicit1_0)
            .map_err(|e| format!("line {line}: attribute {key}: {e}"))?
            .into_owned();
        attrs.push((local(&key), value));
    }
    Ok(Node {
        name: local(e.name().as_ref()),
        attrs,
        children: Vec::new(),
        line,
    })
}

/// The root element of `text`, or the reason it is not well-formed XML (with its line).
pub(crate) fn parse(text: &str) -> Result<Node, String> {
    let mut reader = quick_xml::Reader::from_str(text);
    let line_at = |pos: u64| {
        text.as_bytes()[..(pos as usize).min(text.len())]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    };
    let mut stack: Vec<Node> = Vec::new();
    let mut root = None;
    loop {
        let pos = reader.buffer_position();
        let ev = reader
            .read_event()
            .map_err(|e| format!("line {}: {e}", line_at(reader.error_position())))?;
        match ev {
            Event::Start(e) => stack.push(node(&e, line_at(pos))?),
            Event::Empty(e) => {
                let n = node(&e, line_at(pos))?;
                match stack.last_mut() {
                    Some(p) => p.children.push(n),
                    None if root.is_none() => root = Some(n),
                    None => return Err(format!("line {}: a second root element", n.line)),
                }
            }
            Event::End(_) => {
                let n = stack.pop().ok_or("unbalanced end tag")?;
                match stack.last_mut() {
                    Some(p) => p.children.push(n),
                    None if root.is_none() => root = Some(n),
                    None => return Err(format!("line {}: a second root element", n.line)),
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        return Err(format!(
            "line {}: element {} is not closed",
            open.line, open.name
        ));
    }
    root.ok_or_else(|| "no root element".into())
}
