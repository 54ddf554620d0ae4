//! The event pre-pass: well-formedness, where each element is, and the element order rules.
//!
//! The pre-pass builds a light tree of element names and positions (the content of
//! `Annotations` / `VendorAnnotations` is checked for well-formedness but not recorded). The
//! serde stage sees the same elements in the same order, so the n-th variable it returns is
//! the n-th `ScalarVariable` node here, which gives every later error its line and column.

use super::{Pos, ReadError};
use crate::write::FmiVersion;
use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};
use std::collections::HashMap;

/// Deepest element nesting accepted (FMI documents need about ten levels).
pub(super) const MAX_DEPTH: usize = 256;

/// Byte offsets of the line starts, to turn byte positions into line and column.
struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    fn new(text: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(
            text.bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'\n')
                .map(|(i, _)| i + 1),
        );
        LineIndex { starts }
    }

    /// The 1-based line and column (in characters) of a byte offset.
    fn pos(&self, text: &str, offset: usize) -> Pos {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = match self.starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        };
        let start = self.starts.get(line).copied().unwrap_or(0).min(offset);
        let column = text.get(start..offset).map_or(0, |s| s.chars().count()) + 1;
        Pos {
            line: line + 1,
            column,
        }
    }
}

/// One recorded element.
#[derive(Debug)]
pub(super) struct Node {
    name: String,
    pos: Pos,
    children: Vec<usize>,
}

/// The recorded elements; node 0 is the root.
#[derive(Debug)]
pub(super) struct Doc {
    nodes: Vec<Node>,
    root_attributes: Vec<(String, String)>,
    end: Pos,
}

impl Doc {
    /// The root element.
    pub(super) const ROOT: usize = 0;

    /// Name of an element.
    pub(super) fn name(&self, id: usize) -> &str {
        self.nodes.get(id).map_or("", |n| n.name.as_str())
    }

    /// Position of an element.
    pub(super) fn pos(&self, id: usize) -> Pos {
        self.nodes.get(id).map_or(self.end, |n| n.pos)
    }

    /// Position of an optional element, or of a fallback element.
    pub(super) fn pos_or(&self, id: Option<usize>, fallback: usize) -> Pos {
        self.pos(id.unwrap_or(fallback))
    }

    /// The child elements of an element, in document order.
    pub(super) fn children(&self, id: usize) -> &[usize] {
        self.nodes.get(id).map_or(&[], |n| n.children.as_slice())
    }

    /// The first child with this name.
    pub(super) fn child(&self, id: usize, name: &str) -> Option<usize> {
        self.children(id)
            .iter()
            .copied()
            .find(|&c| self.name(c) == name)
    }

    /// The children whose names are in `names`, in document order.
    pub(super) fn children_named(&self, id: usize, names: &[&str]) -> Vec<usize> {
        self.children(id)
            .iter()
            .copied()
            .filter(|&c| names.contains(&self.name(c)))
            .collect()
    }

    /// An attribute of the root element (unescaped).
    pub(super) fn root_attribute(&self, name: &str) -> Option<&str> {
        self.root_attributes
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
}

/// Elements whose content is free-form and not recorded.
const OPAQUE: [&str; 2] = ["Annotations", "VendorAnnotations"];

/// The XML entities that need no declaration.
const PREDEFINED_ENTITIES: [&str; 5] = ["lt", "gt", "amp", "apos", "quot"];

/// One open element during the scan: its node (if recorded) and whether its children are.
struct Open {
    node: Option<usize>,
    record_children: bool,
    name: String,
    pos: Pos,
}

/// Reads the whole document with the event reader: checks that it is well-formed and records
/// the elements.
pub(super) fn scan(text: &str) -> Result<Doc, ReadError> {
    let lines = LineIndex::new(text);
    let at = |offset: u64| lines.pos(text, usize::try_from(offset).unwrap_or(usize::MAX));
    let mut reader = Reader::from_str(text);
    reader.config_mut().enable_all_checks(true);
    let mut doc = Doc {
        nodes: Vec::new(),
        root_attributes: Vec::new(),
        end: at(text.len() as u64),
    };
    let mut stack: Vec<Open> = Vec::new();
    let mut root_closed = false;
    loop {
        let offset = reader.buffer_position();
        let event = match reader.read_event() {
            Ok(event) => event,
            Err(e) => {
                return Err(ReadError::at(
                    at(reader.error_position()),
                    format!("not well-formed XML: {e}"),
                ));
            }
        };
        let pos = at(offset);
        match event {
            Event::Start(e) => {
                let open = open_element(&mut doc, &stack, &e, pos, root_closed)?;
                stack.push(open);
            }
            Event::Empty(e) => {
                open_element(&mut doc, &stack, &e, pos, root_closed)?;
                root_closed |= stack.is_empty();
            }
            Event::End(_) => {
                stack.pop();
                root_closed |= stack.is_empty();
            }
            Event::Text(t) => {
                if !t.trim_ascii().is_empty() {
                    let blank = t.len() - t.trim_ascii_start().len();
                    let start = at(offset.saturating_add(blank as u64));
                    record_text(&mut doc, &stack, start)?;
                }
            }
            Event::CData(_) => record_text(&mut doc, &stack, pos)?,
            Event::GeneralRef(r) => {
                if stack.is_empty() {
                    return Err(ReadError::at(
                        pos,
                        "entity reference outside the root element",
                    ));
                }
                let valid = if r.is_char_ref() {
                    matches!(r.resolve_char_ref(), Ok(Some(_)))
                } else {
                    PREDEFINED_ENTITIES.contains(&&*r.xml10_content())
                };
                if !valid {
                    return Err(ReadError::at(
                        pos,
                        format!(
                            "not well-formed XML: unknown or invalid entity &{}; (use &lt; &gt; \
                             &amp; &apos; &quot; or a character reference such as &#65;)",
                            r.xml10_content()
                        ),
                    ));
                }
            }
            Event::Eof => break,
            Event::Decl(_) | Event::PI(_) | Event::Comment(_) | Event::DocType(_) => {}
        }
    }
    if let Some(open) = stack.last() {
        return Err(ReadError::at(
            doc.end,
            format!(
                "not well-formed XML: the document ends before <{}> (opened at line {}) is \
                 closed; add </{}>",
                open.name, open.pos.line, open.name
            ),
        ));
    }
    if doc.nodes.is_empty() {
        return Err(ReadError::at(
            doc.end,
            "the document has no root element; expected <fmiModelDescription>",
        ));
    }
    Ok(doc)
}

/// Name of the pseudo-element recorded for text content (it can break up lists).
const TEXT: &str = "#text";

/// Records non-blank text (or CDATA) content; outside the root it is an error.
fn record_text(doc: &mut Doc, stack: &[Open], pos: Pos) -> Result<(), ReadError> {
    let Some(parent) = stack.last() else {
        return Err(ReadError::at(
            pos,
            "text outside the root element; all content belongs inside <fmiModelDescription>",
        ));
    };
    if let Some(p) = parent.node.filter(|_| parent.record_children) {
        let id = doc.nodes.len();
        doc.nodes.push(Node {
            name: TEXT.to_owned(),
            pos,
            children: Vec::new(),
        });
        if let Some(p) = doc.nodes.get_mut(p) {
            p.children.push(id);
        }
    }
    Ok(())
}

/// Checks and records a start (or empty) tag.
fn open_element(
    doc: &mut Doc,
    stack: &[Open],
    e: &BytesStart<'_>,
    pos: Pos,
    root_closed: bool,
) -> Result<Open, ReadError> {
    let name = e.name().as_ref().to_owned();
    if stack.is_empty() && root_closed {
        return Err(ReadError::at(
            pos,
            format!(
                "second root element <{name}>; a document has exactly one root element, \
                 <fmiModelDescription>"
            ),
        ));
    }
    if stack.len() >= MAX_DEPTH {
        return Err(ReadError::at(
            pos,
            format!("elements are nested more than {MAX_DEPTH} levels deep"),
        ));
    }
    let mut attributes = Vec::new();
    for attr in e.attributes() {
        let attr = attr.map_err(|err| {
            ReadError::at(
                pos,
                format!("not well-formed XML: bad attribute syntax in <{name}>: {err}"),
            )
        })?;
        let value = attr
            .normalized_value(XmlVersion::Implicit1_0)
            .map_err(|err| {
                ReadError::at(
                    pos,
                    format!(
                        "not well-formed XML: attribute {} of <{name}>: {err}",
                        attr.key.as_ref()
                    ),
                )
            })?;
        if stack.is_empty() {
            attributes.push((attr.key.as_ref().to_owned(), value.into_owned()));
        }
    }
    if stack.is_empty() {
        doc.root_attributes = attributes;
    }
    let parent = stack.last();
    let recorded = parent.is_none_or(|p| p.record_children);
    let node = if recorded {
        let id = doc.nodes.len();
        doc.nodes.push(Node {
            name: name.clone(),
            pos,
            children: Vec::new(),
        });
        if let Some(p) = parent
            .and_then(|p| p.node)
            .and_then(|pid| doc.nodes.get_mut(pid))
        {
            p.children.push(id);
        }
        Some(id)
    } else {
        None
    };
    Ok(Open {
        node,
        record_children: recorded && !OPAQUE.contains(&name.as_str()),
        name,
        pos,
    })
}

/// Order of the children of `<fmiModelDescription>` in FMI 2.0.
const ROOT_ORDER_2: [&str; 9] = [
    "ModelExchange",
    "CoSimulation",
    "UnitDefinitions",
    "TypeDefinitions",
    "LogCategories",
    "DefaultExperiment",
    "VendorAnnotations",
    "ModelVariables",
    "ModelStructure",
];

/// Order of the children of `<fmiModelDescription>` in FMI 3.0.
const ROOT_ORDER_3: [&str; 9] = [
    "ModelExchange",
    "CoSimulation",
    "ScheduledExecution",
    "UnitDefinitions",
    "TypeDefinitions",
    "LogCategories",
    "DefaultExperiment",
    "ModelVariables",
    "ModelStructure",
];

/// Order of the children of `<ModelStructure>` in FMI 2.0 (each at most once).
const STRUCTURE_ORDER_2: [&str; 3] = ["Outputs", "Derivatives", "InitialUnknowns"];

/// Order of the children of `<ModelStructure>` in FMI 3.0 (each repeated).
pub(super) const STRUCTURE_ORDER_3: [&str; 5] = [
    "Output",
    "ContinuousStateDerivative",
    "ClockedState",
    "InitialUnknown",
    "EventIndicator",
];

/// Child elements that serde reads as a list: all of them must stand together.
const LISTED: [&str; 11] = [
    "Unit",
    "DisplayUnit",
    "Category",
    "Item",
    "ScalarVariable",
    "SimpleType",
    "Unknown",
    "Dimension",
    "Start",
    "Alias",
    "File",
];

/// Child elements that may appear at most once in their parent.
const SINGLE: [&str; 10] = [
    "BaseUnit",
    "Real",
    "Integer",
    "Boolean",
    "String",
    "Enumeration",
    "Outputs",
    "Derivatives",
    "InitialUnknowns",
    "SourceFiles",
];

/// The FMI version named by `fmiVersion`, or an error naming the value.
fn version(doc: &Doc) -> Result<FmiVersion, ReadError> {
    let root = doc.pos(Doc::ROOT);
    let Some(v) = doc.root_attribute("fmiVersion") else {
        return Err(ReadError::at(
            root,
            "<fmiModelDescription> is missing the required attribute fmiVersion; use \
             fmiVersion=\"2.0\" or fmiVersion=\"3.0\"",
        ));
    };
    let v = v.trim();
    let three_patch = v
        .strip_prefix("3.0.")
        .is_some_and(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
    if v == "2.0" {
        Ok(FmiVersion::Fmi2)
    } else if v == "3.0" || three_patch {
        Ok(FmiVersion::Fmi3)
    } else {
        Err(ReadError::at(
            root,
            format!(
                "fmiVersion=\"{v}\" is not supported; this reader accepts \"2.0\" (FMI 2.0) and \
                 \"3.0\" or \"3.0.x\" (FMI 3.0)"
            ),
        ))
    }
}

/// Checks that the children of `parent` named in `order` come in that order (and, unless
/// `repeat`, at most once each); other children are ignored.
fn check_order(doc: &Doc, parent: usize, order: &[&str], repeat: bool) -> Result<(), ReadError> {
    let mut latest: Option<(usize, usize)> = None; // (rank, node) of the highest rank so far
    let mut seen: HashMap<usize, usize> = HashMap::new();
    for &child in doc.children(parent) {
        let name = doc.name(child);
        let Some(rank) = order.iter().position(|&n| n == name) else {
            continue;
        };
        if let Some(&first) = seen.get(&rank).filter(|_| !repeat) {
            return Err(ReadError::at(
                doc.pos(child),
                format!(
                    "<{name}> appears a second time in <{}> (first at line {}); only one is \
                     allowed",
                    doc.name(parent),
                    doc.pos(first).line
                ),
            ));
        }
        if let Some((_, top_node)) = latest.filter(|&(top, _)| rank < top) {
            let later = doc.name(top_node);
            return Err(ReadError::at(
                doc.pos(child),
                format!(
                    "<{name}> is out of order: {later} must come after {name}, but <{later}> \
                     is already at line {}; the order in <{}> is {}",
                    doc.pos(top_node).line,
                    doc.name(parent),
                    order.join(", ")
                ),
            ));
        }
        seen.entry(rank).or_insert(child);
        if latest.is_none_or(|(top, _)| rank > top) {
            latest = Some((rank, child));
        }
    }
    Ok(())
}

/// Checks that list elements stand together and single elements appear once in every element
/// that serde reads with named fields.
fn check_grouping(doc: &Doc, version: FmiVersion) -> Result<(), ReadError> {
    let value_lists: &[&str] = match version {
        FmiVersion::Fmi2 => &[],
        FmiVersion::Fmi3 => &["ModelVariables", "TypeDefinitions", "ModelStructure"],
    };
    for (id, node) in doc.nodes.iter().enumerate() {
        if id == Doc::ROOT || value_lists.contains(&node.name.as_str()) {
            continue;
        }
        let mut last: HashMap<&str, (usize, usize)> = HashMap::new(); // name -> (seq, node)
        for (seq, &child) in node.children.iter().enumerate() {
            let name = doc.name(child);
            let listed = LISTED.contains(&name);
            if !listed && !SINGLE.contains(&name) {
                continue;
            }
            if let Some(&(prev_seq, prev)) = last.get(name) {
                if !listed {
                    return Err(ReadError::at(
                        doc.pos(child),
                        format!(
                            "<{name}> appears a second time in <{}> (first at line {}); only \
                             one is allowed",
                            node.name,
                            doc.pos(prev).line
                        ),
                    ));
                }
                if prev_seq + 1 != seq {
                    let between = node.children.get(prev_seq + 1).copied().unwrap_or(child);
                    let separator = match doc.name(between) {
                        TEXT => "text".to_owned(),
                        other => format!("<{other}>"),
                    };
                    return Err(ReadError::at(
                        doc.pos(child),
                        format!(
                            "the <{name}> elements of <{}> must stand together, but {separator} \
                             (line {}) separates this one from the one at line {}",
                            node.name,
                            doc.pos(between).line,
                            doc.pos(prev).line
                        ),
                    ));
                }
            }
            last.insert(name, (seq, child));
        }
    }
    Ok(())
}

/// The structural rules checked on the element tree alone: the root element, the FMI version,
/// the order of the top-level elements, and the presence of `<ModelVariables>`.
pub(super) fn check_structure(doc: &Doc) -> Result<FmiVersion, ReadError> {
    let root_name = doc.name(Doc::ROOT);
    if root_name != "fmiModelDescription" {
        return Err(ReadError::at(
            doc.pos(Doc::ROOT),
            format!(
                "the root element is <{root_name}>; a model description's root element is \
                 <fmiModelDescription>"
            ),
        ));
    }
    let version = version(doc)?;
    let (order, structure_order, repeat): (&[&str], &[&str], bool) = match version {
        FmiVersion::Fmi2 => (&ROOT_ORDER_2, &STRUCTURE_ORDER_2, false),
        FmiVersion::Fmi3 => (&ROOT_ORDER_3, &STRUCTURE_ORDER_3, true),
    };
    check_order(doc, Doc::ROOT, order, false)?;
    if doc.child(Doc::ROOT, "ModelVariables").is_none() {
        return Err(ReadError::at(
            doc.pos(Doc::ROOT),
            "<fmiModelDescription> has no <ModelVariables>; it is required (after \
             <DefaultExperiment>, before <ModelStructure>), even if empty",
        ));
    }
    if let Some(ms) = doc.child(Doc::ROOT, "ModelStructure") {
        check_order(doc, ms, structure_order, repeat)?;
    }
    check_grouping(doc, version)?;
    Ok(version)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_are_one_based_lines_and_character_columns() {
        let text = "ab\ncdé\nf";
        let lines = LineIndex::new(text);
        assert_eq!(lines.pos(text, 0), Pos { line: 1, column: 1 });
        assert_eq!(lines.pos(text, 3), Pos { line: 2, column: 1 });
        assert_eq!(lines.pos(text, 7), Pos { line: 2, column: 4 });
        assert_eq!(lines.pos(text, 6), Pos { line: 2, column: 3 }); // inside 'é'
        assert_eq!(lines.pos(text, 99), Pos { line: 3, column: 2 });
    }

    #[test]
    fn records_elements_but_not_annotation_content() {
        let text = "<a>\n  <b x=\"1\"/>\n  <Annotations><Tool><c/></Tool></Annotations>\n</a>";
        let doc = scan(text).unwrap();
        assert_eq!(doc.name(Doc::ROOT), "a");
        let kids = doc.children(Doc::ROOT);
        assert_eq!(kids.len(), 2);
        assert_eq!(doc.pos(kids[0]), Pos { line: 2, column: 3 });
        assert!(doc.children(kids[1]).is_empty());
    }

    #[test]
    fn rejects_deep_nesting_second_roots_and_unknown_entities() {
        let deep = "<a>".repeat(MAX_DEPTH + 1) + &"</a>".repeat(MAX_DEPTH + 1);
        assert!(scan(&deep).unwrap_err().message.contains("nested"));
        assert!(
            scan("<a/><b/>")
                .unwrap_err()
                .message
                .contains("second root")
        );
        let e = scan("<a>\n &foo;</a>").unwrap_err();
        assert_eq!((e.line, e.column), (Some(2), Some(2)));
        assert!(e.message.contains("&foo;"));
        assert!(scan("<a>&#65;&amp;</a>").is_ok());
        assert!(scan("<a x=\"&bar;\"/>").is_err());
        assert!(scan("<a x=\"1\" x=\"2\"/>").is_err());
        assert!(scan("  ").unwrap_err().message.contains("no root"));
    }
}
