//! `--set KEY=VALUE`: a value read as TOML, set at a dotted path of the scene document.

/// Parses a `--set` value: any TOML value (`3`, `2.5`, `true`, `"FR-3"`, `[1.0, 2.0]`); a bare word
/// that is not TOML is taken as a string.
pub fn parse_value(text: &str) -> toml::Value {
    match format!("v = {text}").parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(text.into())),
        Err(_) => toml::Value::String(text.into()),
    }
}

/// Sets a dotted key in a scene document, creating tables on the way. A segment that names an
/// array of tables (`dampers.position_m`) sets the key in every element, creating one element if
/// the array is empty or absent. Whether the key exists is checked when the scene is resolved.
pub fn set_path(doc: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = path.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err("a key path is dot-separated names, e.g. `wind.speed_mps`".into());
    }
    set_in(doc, &parts, value)
}

fn set_in(t: &mut toml::Table, parts: &[&str], value: toml::Value) -> Result<(), String> {
    let (head, rest) = (parts[0], &parts[1..]);
    if rest.is_empty() {
        t.insert(head.to_string(), value);
        return Ok(());
    }
    let array_key = head == "dampers";
    let entry = t.entry(head.to_string()).or_insert_with(|| {
        if array_key {
            toml::Value::Array(vec![])
        } else {
            toml::Value::Table(toml::Table::new())
        }
    });
    match entry {
        toml::Value::Table(inner) => set_in(inner, rest, value),
        toml::Value::Array(items) => {
            if items.is_empty() {
                items.push(toml::Value::Table(toml::Table::new()));
            }
            for item in items.iter_mut() {
                match item {
                    toml::Value::Table(inner) => set_in(inner, rest, value.clone())?,
                    _ => return Err(format!("`{head}` is not an array of tables")),
                }
            }
            Ok(())
        }
        _ => Err(format!("`{head}` is a value, not a table")),
    }
}
