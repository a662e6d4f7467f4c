//! What a column label names: a coordinate value or speed, as a bare name or a state path.

/// Which coordinate quantity a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// The generalized coordinate q (rad or m; deg when the file is in degrees).
    Value,
    /// The generalized speed u (rad/s or m/s; deg/s when the file is in degrees).
    Speed,
}

/// A column label read as a coordinate reference.
///
/// * `/jointset/<joint>/<coord>/value` → joint `Some(joint)`, coordinate, [`Quantity::Value`]
/// * `/jointset/<joint>/<coord>/speed` → the same with [`Quantity::Speed`]
/// * any other absolute path ending in `/<coord>/value|speed` (e.g. a coordinate owned by a
///   joint elsewhere in the tree) → joint `None`, `path` = the coordinate's path
/// * a bare name without `/` (legacy `.mot` columns such as `r_elbow_flex`) → coordinate =
///   the label, [`Quantity::Value`]
///
/// Other labels (`/forceset/m/activation`, `a/b`) are not coordinate columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ColumnId<'a> {
    /// The full label.
    pub label: &'a str,
    /// The coordinate's absolute path (`/jointset/j/c`) for path labels, `None` for bare names.
    pub path: Option<&'a str>,
    /// Joint name when the label is `/jointset/<joint>/<coord>/…`.
    pub joint: Option<&'a str>,
    /// Coordinate name.
    pub coordinate: &'a str,
    /// Value or speed.
    pub quantity: Quantity,
}

impl<'a> ColumnId<'a> {
    /// Reads `label` as a coordinate column; `None` if it is not one.
    pub fn parse(label: &'a str) -> Option<Self> {
        if !label.starts_with('/') {
            if label.is_empty() || label.contains('/') {
                return None;
            }
            return Some(ColumnId {
                label,
                path: None,
                joint: None,
                coordinate: label,
                quantity: Quantity::Value,
            });
        }
        let (parent, last) = label.rsplit_once('/')?;
        let quantity = match last {
            "value" => Quantity::Value,
            "speed" => Quantity::Speed,
            _ => return None,
        };
        let (owner, coordinate) = parent.rsplit_once('/')?;
        if coordinate.is_empty() {
            return None;
        }
        let joint = owner
            .strip_prefix("/jointset/")
            .filter(|j| !j.is_empty() && !j.contains('/'));
        Some(ColumnId {
            label,
            path: Some(parent),
            joint,
            coordinate,
            quantity,
        })
    }

    /// True if the label was a state path (starts with `/`).
    pub fn is_path(&self) -> bool {
        self.path.is_some()
    }
}

/// The OpenSim 4.x state path of a coordinate value: `/jointset/<joint>/<coord>/value`.
pub fn coordinate_value_path(joint: &str, coordinate: &str) -> String {
    format!("/jointset/{joint}/{coordinate}/value")
}

/// The OpenSim 4.x state path of a coordinate speed: `/jointset/<joint>/<coord>/speed`.
pub fn coordinate_speed_path(joint: &str, coordinate: &str) -> String {
    format!("/jointset/{joint}/{coordinate}/speed")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_state_paths_and_bare_names() {
        let v = ColumnId::parse("/jointset/wrist_hand/flexion/value").unwrap();
        assert_eq!(v.joint, Some("wrist_hand"));
        assert_eq!(v.coordinate, "flexion");
        assert_eq!(v.quantity, Quantity::Value);
        assert_eq!(v.path, Some("/jointset/wrist_hand/flexion"));
        let s = ColumnId::parse("/jointset/wrist_hand/flexion/speed").unwrap();
        assert_eq!(s.quantity, Quantity::Speed);
        let b = ColumnId::parse("r_elbow_flex").unwrap();
        assert_eq!(
            (b.coordinate, b.path, b.quantity),
            ("r_elbow_flex", None, Quantity::Value)
        );
        assert!(ColumnId::parse("/forceset/m/activation").is_none());
        assert!(ColumnId::parse("a/b").is_none());
        assert!(ColumnId::parse("/value").is_none());
        assert!(ColumnId::parse("").is_none());
    }
}
