//! Every parameter of model.md section 8: name, unit, default, valid range and description come
//! from `modelDescription/modelDescription.xml` (generated table), so the FMU, the CLI and the
//! diagnosis all check the same limits.

/// Real or Integer FMI type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarKind {
    Real,
    Integer,
}

/// FMI causality of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    /// A continuous state that is no output (Model Exchange); `index` is its place in the state.
    State,
    /// The time derivative of continuous state `index` (Model Exchange).
    Derivative,
}

/// One row of the variable table.
#[derive(Clone, Copy, Debug)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub kind: VarKind,
    pub causality: Causality,
    /// Index among the variables of the same causality.
    pub index: usize,
    pub tunable: bool,
    pub start: f64,
    pub min: f64,
    pub max: f64,
    pub unit: &'static str,
    pub description: &'static str,
}

include!(concat!(env!("OUT_DIR"), "/variables.rs"));

/// A rejected parameter or model configuration, with what the user needs to fix it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("unknown parameter '{0}'{hint}", hint = suggestion(.0))]
    UnknownParameter(String),
    #[error("parameter '{name}' = {value} is not a finite number")]
    NotFinite { name: &'static str, value: f64 },
    #[error(
        "parameter '{name}' = {value} {unit} is outside its physical range [{min}, {max}] {unit}"
    )]
    OutOfRange {
        name: &'static str,
        value: f64,
        min: f64,
        max: f64,
        unit: &'static str,
    },
    #[error("parameter '{name}' = {value} must be an integer")]
    NotInteger { name: &'static str, value: f64 },
    #[error("{0}")]
    Inconsistent(String),
}

fn suggestion(name: &str) -> String {
    did_you_mean(name, Causality::Parameter)
        .map(|s| format!(" (did you mean '{s}'?)"))
        .unwrap_or_default()
}

/// The variable-table row of parameter `index`.
pub fn parameter_info(index: usize) -> &'static Variable {
    VARIABLES
        .iter()
        .find(|v| v.causality == Causality::Parameter && v.index == index)
        .expect("generated table holds every parameter index")
}

/// The known name of `causality` closest to `name`, when it is close enough to be a typo.
pub fn did_you_mean(name: &str, causality: Causality) -> Option<&'static str> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == causality)
        .map(|v| (strsim::jaro_winkler(name, v.name), v.name))
        .filter(|(score, _)| *score > 0.85)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, n)| n)
}

/// A hint for a CSV whose header did not split on commas (e.g. written with ';' or tabs).
pub fn separator_hint(header: &[String]) -> String {
    match header {
        [only] => [';', '\t', ' ']
            .iter()
            .find(|c| only.contains(**c))
            .map(|c| {
                format!(
                    " (the header is one column with {:?} in it: the file seems to be separated by {:?}; HydroWave reads comma-separated files)",
                    only, c
                )
            })
            .unwrap_or_default(),
        _ => String::new(),
    }
}

/// Looks a variable up by its canonical name.
pub fn variable_by_name(name: &str) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.name == name)
}

/// Looks a variable up by its value reference: an index into `VARIABLES`, derived from it once
/// (the getters look up every reference of every call after every step; a binary search was
/// a tenth of a 1 ms co-simulation step).
pub fn variable_by_vr(vr: u32) -> Option<&'static Variable> {
    static BY_VR: std::sync::OnceLock<Vec<u16>> = std::sync::OnceLock::new();
    let by_vr = BY_VR.get_or_init(|| {
        let top = VARIABLES.iter().map(|v| v.vr as usize).max().unwrap_or(0);
        let mut t = vec![u16::MAX; top + 1];
        for (i, v) in VARIABLES.iter().enumerate() {
            t[v.vr as usize] = i as u16;
        }
        t
    });
    VARIABLES.get(*by_vr.get(vr as usize)? as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_increase_and_are_unique() {
        assert!(VARIABLES.windows(2).all(|w| w[0].vr < w[1].vr));
        for v in VARIABLES {
            assert_eq!(variable_by_vr(v.vr).map(|x| x.name), Some(v.name));
        }
        assert!(
            variable_by_vr(0).is_none()
                && variable_by_vr(105).is_none()
                && variable_by_vr(9999).is_none()
        );
    }
}

/// Parameter values, indexed by `param::*`.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    values: [f64; N_PARAMS],
}

impl Default for Parameters {
    fn default() -> Self {
        let mut values = [0.0; N_PARAMS];
        for v in VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
        {
            values[v.index] = v.start;
        }
        Parameters { values }
    }
}

impl Parameters {
    pub fn get(&self, index: usize) -> f64 {
        self.values[index]
    }

    /// Value of a parameter by canonical name.
    pub fn get_by_name(&self, name: &str) -> Result<f64, ModelError> {
        match variable_by_name(name) {
            Some(v) if v.causality == Causality::Parameter => Ok(self.values[v.index]),
            _ => Err(ModelError::UnknownParameter(name.to_string())),
        }
    }

    /// Checks `value` against the range of parameter `index` and stores it; on error nothing changes.
    pub fn set(&mut self, index: usize, value: f64) -> Result<(), ModelError> {
        check_value(parameter_info(index), value)?;
        self.values[index] = value;
        Ok(())
    }

    pub fn set_by_name(&mut self, name: &str, value: f64) -> Result<(), ModelError> {
        match variable_by_name(name) {
            Some(v) if v.causality == Causality::Parameter => self.set(v.index, value),
            _ => Err(ModelError::UnknownParameter(name.to_string())),
        }
    }
}

/// Range and type check of one value for one variable.
pub fn check_value(v: &'static Variable, value: f64) -> Result<(), ModelError> {
    if !value.is_finite() {
        return Err(ModelError::NotFinite {
            name: v.name,
            value,
        });
    }
    if v.kind == VarKind::Integer && value.fract() != 0.0 {
        return Err(ModelError::NotInteger {
            name: v.name,
            value,
        });
    }
    if value < v.min || value > v.max {
        return Err(ModelError::OutOfRange {
            name: v.name,
            value,
            min: v.min,
            max: v.max,
            unit: v.unit,
        });
    }
    Ok(())
}
