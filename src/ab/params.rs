//! The parameters that differ between two scenes, in words a user reads.
//!
//! Both scenes are serialised (the preset format is the scene) and walked side by side. A
//! light is named by its `name` ("Point light 2 · attenuation.linear 0.09 → 0.14"), other
//! list items by kind and number ("Container 3 · position"); a list of numbers (a colour, a
//! position) is one value. Lights and containers are matched by position in their list; one
//! only A or only B has is "added" or "removed". Numbers print with at most 4 decimals, so an
//! f32 preset value reads as it was typed.

use serde_json::Value;

use crate::scene::Scene;

/// One parameter that differs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Difference {
    /// What it is: "Point light 2 · attenuation.linear", "Render · msaa".
    pub what: String,
    /// Its value in A ("none" when A has none).
    pub a: String,
    /// Its value in B ("none" when B has none).
    pub b: String,
}

impl Difference {
    /// The line with an ASCII arrow, for fonts without "→" (the editor's).
    #[must_use]
    pub fn ascii(&self) -> String {
        format!("{} {} -> {}", self.what, self.a, self.b)
    }
}

impl std::fmt::Display for Difference {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {} → {}", self.what, self.a, self.b)
    }
}

/// How each top-level field is named, and how an item of a list is.
const SECTIONS: [(&str, &str, &str); 9] = [
    ("camera", "Camera", ""),
    ("materials", "Materials", "Material"),
    ("directional_light", "Sun", ""),
    ("point_lights", "Point lights", "Point light"),
    ("spot_lights", "Spotlights", "Spotlight"),
    ("objects", "Containers", "Container"),
    ("background", "Background", ""),
    ("render", "Render", ""),
    // Last: free text, long, and no light's business.
    ("description", "Description", ""),
];

/// Every parameter that differs between `a` and `b`, in the order of the preset file (the
/// description last).
#[must_use]
pub fn differences(a: &Scene, b: &Scene) -> Vec<Difference> {
    let (Ok(Value::Object(va)), Ok(Value::Object(vb))) =
        (serde_json::to_value(a), serde_json::to_value(b))
    else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (key, section, item) in SECTIONS {
        let (x, y) = (va.get(key), vb.get(key));
        match (x, y) {
            (Some(Value::Array(xs)), Some(Value::Array(ys))) if !item.is_empty() => {
                list(item, xs, ys, &mut out);
            }
            _ => walk(section, "", x, y, &mut out),
        }
    }
    out
}

/// A list of lights or containers, matched by position.
fn list(item: &str, xs: &[Value], ys: &[Value], out: &mut Vec<Difference>) {
    for i in 0..xs.len().max(ys.len()) {
        let (x, y) = (xs.get(i), ys.get(i));
        let name = [y, x]
            .into_iter()
            .flatten()
            .find_map(|v| v.get("name").and_then(Value::as_str))
            .filter(|n| !n.is_empty())
            .map_or_else(|| format!("{item} {}", i + 1), str::to_owned);
        match (x, y) {
            (Some(x), Some(y)) => walk(&name, "", Some(x), Some(y), out),
            (None, Some(_)) => out.push(Difference {
                what: name,
                a: "none".into(),
                b: "added".into(),
            }),
            (Some(_), None) => out.push(Difference {
                what: name,
                a: "present".into(),
                b: "removed".into(),
            }),
            (None, None) => {}
        }
    }
}

fn walk(owner: &str, path: &str, x: Option<&Value>, y: Option<&Value>, out: &mut Vec<Difference>) {
    if x == y {
        return;
    }
    if let (Some(Value::Object(mx)), Some(Value::Object(my))) = (x, y) {
        let mut keys: Vec<&String> = mx.keys().collect();
        keys.extend(my.keys().filter(|k| !mx.contains_key(*k)));
        for k in keys {
            let sub = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            walk(owner, &sub, mx.get(k), my.get(k), out);
        }
        return;
    }
    let what = if path.is_empty() {
        owner.to_owned()
    } else {
        format!("{owner} · {path}")
    };
    // Six significant digits read as typed ("0.06", not the slider's 0.060000002); where
    // that prints both sides alike, every digit of the f32s.
    let text = |v: Option<&Value>, exact: bool| v.map_or_else(|| "none".into(), |v| show(v, exact));
    let (mut a, mut b) = (text(x, false), text(y, false));
    if a == b {
        (a, b) = (text(x, true), text(y, true));
    }
    out.push(Difference { what, a, b });
}

/// A value as a user reads it (`exact`: numbers with every digit of their f32).
fn show(v: &Value, exact: bool) -> String {
    match v {
        Value::Null => "none".into(),
        Value::Bool(b) => if *b { "on" } else { "off" }.into(),
        Value::Number(n) => n.as_f64().map_or_else(
            || n.to_string(),
            |x| {
                if exact {
                    number(x)
                } else {
                    crate::numbers::typed(x)
                }
            },
        ),
        Value::String(s) => format!("{s:?}"),
        Value::Array(items) => {
            let parts: Vec<String> = items.iter().map(|v| show(v, exact)).collect();
            format!("({})", parts.join(", "))
        }
        Value::Object(m) => {
            let parts: Vec<String> = m
                .iter()
                .map(|(k, v)| format!("{k}: {}", show(v, exact)))
                .collect();
            format!("{{{}}}", parts.join(", "))
        }
    }
}

/// A number with every digit of its f32: the shortest text that reads back as the same f32
/// (every scene number is one), so two values that differ never print alike.
fn number(x: f64) -> String {
    let s = (x as f32).to_string();
    if s == "-0" { "0".into() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::preset;

    #[test]
    fn an_edited_attenuation_is_named_by_its_light_and_field() {
        let a = preset::default_scene();
        let mut b = a.clone();
        b.point_lights[1].attenuation.linear = 0.14;
        let d = differences(&a, &b);
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!(
            d[0].to_string(),
            format!(
                "{} · attenuation.linear 0.09 → 0.14",
                a.point_lights[1].name
            )
        );
    }

    #[test]
    fn equal_scenes_differ_in_nothing_and_lists_say_added_and_removed() {
        let a = preset::default_scene();
        assert!(differences(&a, &a).is_empty());
        let mut b = a.clone();
        b.point_lights.pop();
        b.render.msaa = 1;
        let d: Vec<String> = differences(&a, &b)
            .iter()
            .map(ToString::to_string)
            .collect();
        assert!(d.iter().any(|s| s.ends_with("present → removed")), "{d:?}");
        assert!(d.iter().any(|s| s.starts_with("Render · msaa")), "{d:?}");
        let back: Vec<String> = differences(&b, &a)
            .iter()
            .map(ToString::to_string)
            .collect();
        assert!(back.iter().any(|s| s.ends_with("none → added")), "{back:?}");
    }

    #[test]
    fn colours_are_one_value_and_numbers_read_as_typed() {
        let a = preset::default_scene();
        let mut b = a.clone();
        b.background = [0.25, 0.5, 1.0];
        let d = differences(&a, &b);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].b, "(0.25, 0.5, 1)");
        assert_eq!(number(0.090_000_003_576_278_69), "0.09");
        assert_eq!(number(-0.0), "0");
        // A slider's value prints as typed, without the f32's noise.
        let mut c = a.clone();
        c.point_lights[0].attenuation.linear = 0.060_000_002;
        let [d] = differences(&a, &c).try_into().expect("one difference");
        assert_eq!(d.b, "0.06");
    }

    #[test]
    fn small_terms_keep_their_significant_digits() {
        let a = preset::default_scene();
        let mut b = a.clone();
        b.point_lights[0].attenuation.quadratic = 9.28e-5;
        let mut c = a.clone();
        c.point_lights[0].attenuation.quadratic = 9.3e-5;
        let [db] = differences(&a, &b).try_into().expect("one difference");
        assert_eq!(db.b, "0.0000928");
        let [dc] = differences(&b, &c).try_into().expect("one difference");
        assert_ne!(dc.a, dc.b, "the change shows: {dc}");
        assert_eq!(number(-0.000_01), "-0.00001");
    }
}
