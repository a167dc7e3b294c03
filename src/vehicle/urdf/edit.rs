//! A vehicle file varied in place: the rail elements read as attribute lists, and one element's
//! attributes changed in the file's text (the rest of the file, comments and layout kept), so a
//! parameter study can vary a stiffness without writing a new file by hand.

use roxmltree::{Document, Node};

use super::{is_rail, RAIL_NS};
use crate::vehicle::VehicleError;

/// One rail element of a vehicle file: its tag (`suspension`, `anti_roll_bar`, `wheelset`),
/// its name (the `link` of a wheelset) and its attributes in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct RailElement {
    /// Tag without the namespace.
    pub tag: String,
    /// `name` (`link` for a wheelset).
    pub name: String,
    /// Attributes in file order, as written.
    pub attributes: Vec<(String, String)>,
}

/// The document of a vehicle file that reads as one (checked, with its bounds, first).
fn parse<'a>(text: &'a str, file: &str) -> Result<Document<'a>, VehicleError> {
    super::read_str(text, file)?;
    Document::parse(text).map_err(|e| VehicleError::Xml {
        file: file.to_string(),
        line: e.pos().row,
        column: e.pos().col,
        message: e.to_string(),
    })
}

fn element_name(n: Node) -> String {
    n.attribute("name")
        .or_else(|| n.attribute("link"))
        .unwrap_or("")
        .to_string()
}

/// The rail elements of a vehicle file's text, in file order.
pub fn rail_elements(text: &str, file: &str) -> Result<Vec<RailElement>, VehicleError> {
    let doc = parse(text, file)?;
    Ok(doc
        .root_element()
        .children()
        .filter(|n| n.is_element() && is_rail(*n))
        .map(|n| RailElement {
            tag: n.tag_name().name().to_string(),
            name: element_name(n),
            attributes: n
                .attributes()
                .filter(|a| a.namespace().is_none())
                .map(|a| (a.name().to_string(), a.value().to_string()))
                .collect(),
        })
        .collect())
}

/// The text with the attributes `changes` of the rail element named `name` set (replaced
/// where the element has them, added otherwise); the result is read again as a vehicle, so a
/// change it refuses is an error naming the element and the value.
pub fn with_element_attributes(
    text: &str,
    file: &str,
    name: &str,
    changes: &[(String, String)],
) -> Result<String, VehicleError> {
    let doc = parse(text, file)?;
    let node = doc
        .root_element()
        .children()
        .find(|n| n.is_element() && is_rail(*n) && element_name(*n) == name)
        .ok_or_else(|| VehicleError::Invalid {
            file: file.to_string(),
            line: 0,
            element: "rail:*".into(),
            context: String::new(),
            value: name.to_string(),
            problem: format!("no rail element of that name (in the namespace {RAIL_NS})"),
        })?;
    // edits as (range, replacement), applied from the end
    let mut edits: Vec<(std::ops::Range<usize>, String)> = Vec::new();
    let start_tag_end = {
        let r = node.range();
        let head = &text[r.clone()];
        let close = head.find('>').map_or(r.end, |i| r.start + i);
        if text[..close].ends_with('/') {
            close - 1
        } else {
            close
        }
    };
    for (key, value) in changes {
        let escaped = value
            .replace('&', "&amp;")
            .replace('"', "&quot;")
            .replace('<', "&lt;");
        match node
            .attributes()
            .find(|a| a.namespace().is_none() && a.name() == key)
        {
            Some(a) => edits.push((a.range_value(), escaped)),
            None => edits.push((
                start_tag_end..start_tag_end,
                format!(" {key}=\"{escaped}\""),
            )),
        }
    }
    edits.sort_by_key(|e| std::cmp::Reverse(e.0.start));
    let mut out = text.to_string();
    for (range, replacement) in edits {
        out.replace_range(range, &replacement);
    }
    super::read_str(&out, file)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const URDF: &str = include_str!("../../../urdf/coach.urdf");

    #[test]
    fn an_element_s_attribute_is_replaced_or_added_and_the_rest_kept() {
        let changed = with_element_attributes(
            URDF,
            "coach.urdf",
            "primary_1_left",
            &[
                ("kx".into(), "5e6".into()),
                ("stop_z".into(), "0.03".into()),
                ("kstop_z".into(), "1e7".into()),
            ],
        )
        .unwrap();
        let els = rail_elements(&changed, "x").unwrap();
        let e = els.iter().find(|e| e.name == "primary_1_left").unwrap();
        let get = |k: &str| e.attributes.iter().find(|a| a.0 == k).map(|a| a.1.as_str());
        assert_eq!(
            (get("kx"), get("ky"), get("stop_z")),
            (Some("5e6"), Some("2.8e7"), Some("0.03"))
        );
        // nothing else moved: the other elements and the comments are as they were
        let others = |t: &str| {
            rail_elements(t, "x")
                .unwrap()
                .into_iter()
                .filter(|e| e.name != "primary_1_left")
                .collect::<Vec<_>>()
        };
        assert_eq!(others(&changed), others(URDF));
        assert_eq!(
            changed.matches("<!--").count(),
            URDF.matches("<!--").count()
        );
        // a value the reader refuses is its error
        let bad = with_element_attributes(
            URDF,
            "coach.urdf",
            "primary_1_left",
            &[("kx".into(), "-1".into())],
        );
        assert!(bad.is_err());
        let none = with_element_attributes(URDF, "coach.urdf", "nothing", &[]);
        assert!(none.unwrap_err().to_string().contains("nothing"));
    }
}
