//! The GUID / instantiation token: a hash of the interface, so it changes when the interface does.

use crate::ModelSpec;

/// FNV-1a over bytes, from a given offset basis.
fn fnv1a(seed: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(seed, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The canonical text of everything an importer relies on (descriptions excluded).
fn canonical(spec: &ModelSpec) -> String {
    let mut text = format!("{}\n", spec.model_identifier);
    for v in &spec.variables {
        text.push_str(&format!(
            "{}|{}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}\n",
            v.value_reference,
            v.name,
            v.ty,
            v.causality,
            v.variability,
            v.initial,
            v.start.map(f64::to_bits),
            v.unit,
            v.min.map(f64::to_bits),
            v.max.map(f64::to_bits),
            v.dependencies
        ));
    }
    text
}

/// The interface token `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` of a model.
pub fn interface_token(spec: &ModelSpec) -> String {
    let text = canonical(spec);
    let hi = fnv1a(0xcbf2_9ce4_8422_2325, text.as_bytes());
    let lo = fnv1a(0x6c62_272e_07bb_0142, text.as_bytes());
    let hex = format!("{hi:016x}{lo:016x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DefaultExperiment, Variable};

    fn spec(vars: Vec<Variable>) -> ModelSpec {
        let de = DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.01,
        };
        ModelSpec::new("M", "m", vars, vec![], de, vec![])
    }

    #[test]
    fn token_changes_with_interface_not_description() {
        let a = spec(vec![
            Variable::time(),
            Variable::input("u", 0.0).describe("one"),
        ]);
        let b = spec(vec![
            Variable::time(),
            Variable::input("u", 0.0).describe("two"),
        ]);
        let c = spec(vec![Variable::time(), Variable::input("v", 0.0)]);
        assert_eq!(a.token(), b.token());
        assert_ne!(a.token(), c.token());
        assert_eq!(a.token().len(), 38);
    }
}
