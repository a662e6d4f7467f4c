//! Reserve actuators from an OpenSim force-set file (what AnalyzeTool's `force_set_files`
//! appends to the model): the `CoordinateActuator` elements of a `<ForceSet>` document, each
//! with `coordinate`, `optimal_force` (default 1), `min_control` (default −∞) and
//! `max_control` (default +∞). Other element types are refused by name.

use std::path::Path;

use super::error::{AnalysisError, Result};
use super::static_optimization::ReserveActuator;

impl ReserveActuator {
    /// Reads the CoordinateActuators of the force-set file `path`.
    pub fn read_force_set(path: &Path) -> Result<Vec<ReserveActuator>> {
        let text = std::fs::read_to_string(path).map_err(|e| AnalysisError::File {
            path: path.to_path_buf(),
            message: format!("{}: {e}", path.display()),
        })?;
        ReserveActuator::parse_force_set(&text).map_err(|message| AnalysisError::File {
            path: path.to_path_buf(),
            message: format!("{}: {message}", path.display()),
        })
    }

    /// Parses the text of a force-set document (see the module documentation).
    pub fn parse_force_set(text: &str) -> std::result::Result<Vec<ReserveActuator>, String> {
        let objects = between(text, "<objects>", "</objects>").unwrap_or(text);
        let mut out = Vec::new();
        let mut rest = objects;
        while let Some(start) = rest.find('<') {
            rest = &rest[start + 1..];
            if rest.starts_with('/') || rest.starts_with('!') || rest.starts_with('?') {
                continue;
            }
            let tag: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            if tag != "CoordinateActuator" {
                return Err(format!(
                    "element <{tag}> in the force set: only CoordinateActuator reserves are \
                     supported"
                ));
            }
            let head_end = rest.find('>').ok_or("unterminated <CoordinateActuator")?;
            let head = &rest[..head_end];
            let name = between(head, "name=\"", "\"")
                .ok_or("a CoordinateActuator without a name attribute")?
                .to_string();
            let close = "</CoordinateActuator>";
            let body_end = rest
                .find(close)
                .ok_or_else(|| format!("CoordinateActuator {name:?} is not closed"))?;
            let body = &rest[head_end + 1..body_end];
            let number = |tag: &str, default: f64| -> std::result::Result<f64, String> {
                match between(body, &format!("<{tag}>"), &format!("</{tag}>")) {
                    None => Ok(default),
                    Some(v) => v.trim().parse::<f64>().map_err(|_| {
                        format!(
                            "CoordinateActuator {name:?}: <{tag}> {:?} is not a number",
                            v
                        )
                    }),
                }
            };
            let coordinate = between(body, "<coordinate>", "</coordinate>")
                .map(|s| s.trim().to_string())
                .ok_or_else(|| format!("CoordinateActuator {name:?} names no <coordinate>"))?;
            out.push(ReserveActuator {
                coordinate,
                optimal_force: number("optimal_force", 1.0)?,
                min_control: number("min_control", f64::NEG_INFINITY)?,
                max_control: number("max_control", f64::INFINITY)?,
                name,
            });
            rest = &rest[body_end + close.len()..];
        }
        Ok(out)
    }
}

/// The text between the first `open` and the next `close`.
fn between<'a>(text: &'a str, open: &str, close: &str) -> Option<&'a str> {
    let a = text.find(open)? + open.len();
    let b = text[a..].find(close)? + a;
    Some(&text[a..b])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_coordinate_actuators_with_defaults() {
        let text = r#"<?xml version="1.0"?><OpenSimDocument><ForceSet name="r"><objects>
            <CoordinateActuator name="pip_reserve"><coordinate> 2pm_flexion </coordinate>
            <optimal_force>0.1</optimal_force><min_control>-1</min_control>
            <max_control>Inf</max_control></CoordinateActuator>
            <CoordinateActuator name="b"><coordinate>x</coordinate></CoordinateActuator>
            </objects></ForceSet></OpenSimDocument>"#;
        let r = ReserveActuator::parse_force_set(text).unwrap();
        assert_eq!(r.len(), 2);
        assert_eq!(r[0].name, "pip_reserve");
        assert_eq!(r[0].coordinate, "2pm_flexion");
        assert_eq!((r[0].optimal_force, r[0].min_control), (0.1, -1.0));
        assert_eq!(r[0].max_control, f64::INFINITY);
        assert_eq!(r[1].optimal_force, 1.0);
        assert_eq!(r[1].min_control, f64::NEG_INFINITY);
    }

    #[test]
    fn refuses_other_elements_and_bad_numbers() {
        let other = "<objects><PointActuator name=\"p\"></PointActuator></objects>";
        assert!(ReserveActuator::parse_force_set(other)
            .unwrap_err()
            .contains("PointActuator"));
        let bad = "<objects><CoordinateActuator name=\"a\"><coordinate>x</coordinate>\
                   <optimal_force>abc</optimal_force></CoordinateActuator></objects>";
        assert!(ReserveActuator::parse_force_set(bad)
            .unwrap_err()
            .contains("optimal_force"));
    }
}
