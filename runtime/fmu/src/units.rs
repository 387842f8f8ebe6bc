//! The spec's unit strings (`N m/rad`, `kg m^2`, `m/s^2`) as exponents of the SI base units,
//! for the `<BaseUnit>` elements of the model description: factors separated by spaces, an
//! optional integer power `^n` each, and everything after one `/` in the denominator.

/// Exponents of kg, m, s and rad (the FMI `<BaseUnit>` attributes this project's units use).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
}

impl BaseUnit {
    fn scaled_add(self, other: BaseUnit, power: i32) -> BaseUnit {
        BaseUnit {
            kg: self.kg + power * other.kg,
            m: self.m + power * other.m,
            s: self.s + power * other.s,
            rad: self.rad + power * other.rad,
        }
    }

    /// The exponents as FMI `<BaseUnit>` attributes (`kg="1" m="1" s="-2"`), zeros left out.
    pub fn attributes(&self) -> String {
        [
            ("kg", self.kg),
            ("m", self.m),
            ("s", self.s),
            ("rad", self.rad),
        ]
        .iter()
        .filter(|(_, e)| *e != 0)
        .map(|(name, e)| format!(" {name}=\"{e}\""))
        .collect()
    }
}

/// The base-unit exponents of one symbol, for the symbols the specs use.
fn symbol(name: &str) -> Option<BaseUnit> {
    let unit = |kg, m, s, rad| BaseUnit { kg, m, s, rad };
    Some(match name {
        "1" => unit(0, 0, 0, 0),
        "kg" => unit(1, 0, 0, 0),
        "m" => unit(0, 1, 0, 0),
        "s" => unit(0, 0, 1, 0),
        "rad" => unit(0, 0, 0, 1),
        "N" => unit(1, 1, -2, 0),
        "J" => unit(1, 2, -2, 0),
        "W" => unit(1, 2, -3, 0),
        "Pa" => unit(1, -1, -2, 0),
        _ => return None,
    })
}

/// The base-unit exponents of `unit`, or `None` when it holds a symbol this parser does not
/// know (the unit is then declared without a `<BaseUnit>`).
pub fn base_unit(unit: &str) -> Option<BaseUnit> {
    let (numerator, denominator) = match unit.split_once('/') {
        Some((n, d)) => (n, d),
        None => (unit, ""),
    };
    let mut total = BaseUnit::default();
    for (factors, sign) in [(numerator, 1), (denominator, -1)] {
        for factor in factors.split_whitespace() {
            let (name, power) = match factor.split_once('^') {
                Some((name, power)) => (name, power.parse::<i32>().ok()?),
                None => (factor, 1),
            };
            total = total.scaled_add(symbol(name)?, sign * power);
        }
    }
    Some(total)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn exponents(unit: &str) -> (i32, i32, i32, i32) {
        let b = base_unit(unit).unwrap_or_else(|| panic!("{unit} does not parse"));
        (b.kg, b.m, b.s, b.rad)
    }

    #[test]
    fn units_of_the_specs_reduce_to_si_base_units() {
        assert_eq!(exponents("N m/rad"), (1, 2, -2, -1));
        assert_eq!(exponents("N m s/rad"), (1, 2, -1, -1));
        assert_eq!(exponents("kg m^2"), (1, 2, 0, 0));
        assert_eq!(exponents("m/s^2"), (0, 1, -2, 0));
        assert_eq!(exponents("N s/m"), (1, 0, -1, 0));
        assert_eq!(exponents("W"), (1, 2, -3, 0));
        assert_eq!(exponents("1"), (0, 0, 0, 0));
        assert_eq!(base_unit("furlong/fortnight"), None);
        assert_eq!(base_unit("m^x"), None);
    }

    #[test]
    fn every_unit_of_every_model_parses() {
        for model in occupant_generated::MODELS {
            let layout = crate::layout::Layout::new(model.info());
            for unit in layout.variables().filter_map(|v| layout.unit(v)) {
                assert!(base_unit(&unit).is_some(), "{unit}");
            }
        }
    }

    #[test]
    fn attributes_leave_out_zero_exponents() {
        assert_eq!(
            base_unit("N").unwrap().attributes(),
            " kg=\"1\" m=\"1\" s=\"-2\""
        );
        assert_eq!(base_unit("1").unwrap().attributes(), "");
    }
}
