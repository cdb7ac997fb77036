//! Numbers as an engineer reads them: three significant digits, in the unit a rig's gauges show
//! (bar, mm, ms, L/min), scientific only where no unit makes the number plain.

/// `value` (in SI `unit`) in the display unit, with three significant digits and the unit:
/// 870 kg/m3, 5.20 ms, 0.0300, 12.0 bar, 1.44 GPa, 1.20e-12 m3/(s.Pa).
pub fn engineering(value: f64, unit: &str) -> String {
    let (v, u) = display(value, unit);
    let n = significant(v);
    if u.is_empty() || u == "1" || u == "-" {
        n
    } else {
        format!("{n} {u}")
    }
}

/// The display unit of an SI unit, and the value in it.
fn display(value: f64, unit: &str) -> (f64, &str) {
    match unit {
        "Pa" if value.abs() >= 1e8 => (value * 1e-9, "GPa"),
        "Pa" => (value * 1e-5, "bar"),
        "m" if value.abs() < 1.0 => (value * 1e3, "mm"),
        "s" if value.abs() < 1.0 => (value * 1e3, "ms"),
        "m3/s" => (value * 6e4, "L/min"),
        "m3" if value.abs() < 1e-2 => (value * 1e3, "L"),
        "m/s" if value.abs() < 1.0 => (value * 1e3, "mm/s"),
        _ => (value, unit),
    }
}

/// Three significant digits: fixed point between 1e-3 and 1e5, scientific outside.
pub fn significant(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.2e}");
    }
    let digits = a.log10().floor() as i32;
    let decimals = (2 - digits).max(0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_as_on_a_gauge() {
        assert_eq!(engineering(870.0, "kg/m3"), "870 kg/m3");
        assert_eq!(engineering(0.03, "1"), "0.0300");
        assert_eq!(engineering(0.0052, "s"), "5.20 ms");
        assert_eq!(engineering(12e5, "Pa"), "12.0 bar");
        assert_eq!(engineering(2e-4, "m3/s"), "12.0 L/min");
        assert_eq!(engineering(1.2e-12, "m3/(s.Pa)"), "1.20e-12 m3/(s.Pa)");
        assert_eq!(engineering(-402.4, "N"), "-402 N");
        assert_eq!(engineering(0.000_045, "m"), "0.0450 mm");
        assert_eq!(engineering(1.44e9, "Pa"), "1.44 GPa");
    }
}
