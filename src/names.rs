//! Names of the harness's choices, spelled one way.
//!
//! A choice the user names (a scheme, a plant, a scenario, a throttle law,
//! a sampling, ...) is one fieldless enum, declared in the layer that owns
//! the concept, with one spelling: its kebab-case id (`imc-s`,
//! `linearised-identified`, `paper-step`, `hold-trim`). The same id is what
//! specs and vehicle files hold (serde, `rename_all = "kebab-case"`), what
//! the command line takes (`clap::ValueEnum`, kebab-case by default), what
//! CSV and JSON outputs write, and what messages print.
//!
//! `named_enum!` gives such an enum, from one list of its variants and
//! their ids:
//! - `ALL`: every variant, in the list's order;
//! - `IDS`: their ids, in the same order;
//! - `id()`: the variant's id;
//! - [`std::str::FromStr`]: an id back to its variant, case-insensitive
//!   and with `_` read as `-` (`IMC_i` is `imc-i`), and otherwise an
//!   [`UnknownName`] error listing the valid ids;
//! - [`std::fmt::Display`]: the id.
//!
//! A name with another spelling for another audience (the paper's label
//! of a scheme, `IMC-s`, in Table 2) has its own method beside `id()`.
//! The serde spelling of every such enum equals its ids (the tests check
//! each one).

use std::fmt;

/// An id that names none of an enum's variants (`named_enum!`'s
/// [`std::str::FromStr`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownName {
    /// What the enum names (`scheme`, `plant`, ...).
    pub what: &'static str,
    /// The text given.
    pub value: String,
    /// The valid ids.
    pub valid: &'static [&'static str],
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown {} {:?} (expected one of {})",
            self.what,
            self.value,
            self.valid.join(", ")
        )
    }
}

impl std::error::Error for UnknownName {}

/// Whether `text` is `id` up to case and `_` for `-` (and surrounding
/// white space).
pub fn id_matches(id: &str, text: &str) -> bool {
    let text = text.trim();
    id.len() == text.len()
        && id.bytes().zip(text.bytes()).all(|(a, b)| {
            a == if b == b'_' {
                b'-'
            } else {
                b.to_ascii_lowercase()
            }
        })
}

/// Gives a fieldless enum its names (see the module docs):
///
/// ```ignore
/// named_enum! {
///     /// What the enum names, in messages.
///     Scheme: "scheme" {
///         ImcS => "imc-s",
///         ImcI => "imc-i",
///     }
/// }
/// ```
macro_rules! named_enum {
    ($ty:ident : $what:literal { $($variant:ident => $id:literal),+ $(,)? }) => {
        impl $ty {
            #[doc = concat!("Every ", $what, ", in the order of [`Self::IDS`].")]
            pub const ALL: [$ty; [$($id),+].len()] = [$($ty::$variant),+];

            #[doc = concat!("The id of every ", $what, " (kebab-case), in the order of [`Self::ALL`].")]
            pub const IDS: [&'static str; [$($id),+].len()] = [$($id),+];

            #[doc = concat!(
                "The ", $what, "'s id (kebab-case): its spelling in specs, on the command \
                 line, in CSV and JSON outputs."
            )]
            pub const fn id(self) -> &'static str {
                match self {
                    $($ty::$variant => $id),+
                }
            }
        }

        impl ::std::str::FromStr for $ty {
            type Err = $crate::names::UnknownName;

            #[doc = concat!(
                "Parses a ", $what, "'s id (case-insensitive, `_` read as `-`)."
            )]
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                $ty::ALL
                    .into_iter()
                    .find(|v| $crate::names::id_matches(v.id(), s))
                    .ok_or_else(|| $crate::names::UnknownName {
                        what: $what,
                        value: s.to_string(),
                        valid: &$ty::IDS,
                    })
            }
        }

        impl ::std::fmt::Display for $ty {
            /// The id.
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.id())
            }
        }
    };
}
pub(crate) use named_enum;

#[cfg(test)]
mod tests {
    use super::*;

    /// `T`'s serde spelling, its clap spelling and its ids agree, and each
    /// id parses back.
    fn spelt_one_way<T, const N: usize>(all: [T; N], ids: [&str; N])
    where
        T: Copy
            + PartialEq
            + fmt::Debug
            + fmt::Display
            + std::str::FromStr<Err = UnknownName>
            + serde::Serialize
            + serde::de::DeserializeOwned,
    {
        for (v, id) in all.into_iter().zip(ids) {
            assert_eq!(v.to_string(), id);
            assert_eq!(serde_json::to_string(&v).unwrap(), format!("{id:?}"));
            assert_eq!(serde_json::from_str::<T>(&format!("{id:?}")).unwrap(), v);
            assert_eq!(id.parse::<T>().unwrap(), v);
            assert_eq!(id.to_uppercase().replace('-', "_").parse::<T>().unwrap(), v);
        }
        let e = "no-such-name".parse::<T>().unwrap_err();
        assert!(e.to_string().contains(&ids.join(", ")), "{e}");
    }

    /// Same for the enums the command line takes: clap's spelling is the id.
    fn on_the_command_line<T: clap::ValueEnum + fmt::Display>(all: &[T]) {
        assert_eq!(T::value_variants().len(), all.len());
        for v in T::value_variants() {
            let possible = v.to_possible_value().unwrap();
            assert_eq!(possible.get_name(), v.to_string());
        }
    }

    #[test]
    fn every_name_is_spelt_one_way() {
        use crate::aircraft::PlantHypothesis;
        use crate::campaign::run::FailureKind;
        use crate::campaign::spec::Sampling;
        use crate::design::Scheme;
        use crate::flight::{DisturbanceReading, PlantKind, ScenarioKind, ThrottleLaw};
        spelt_one_way(Scheme::ALL, Scheme::IDS);
        spelt_one_way(PlantKind::ALL, PlantKind::IDS);
        spelt_one_way(ScenarioKind::ALL, ScenarioKind::IDS);
        spelt_one_way(ThrottleLaw::ALL, ThrottleLaw::IDS);
        spelt_one_way(DisturbanceReading::ALL, DisturbanceReading::IDS);
        spelt_one_way(PlantHypothesis::ALL, PlantHypothesis::IDS);
        spelt_one_way(Sampling::ALL, Sampling::IDS);
        spelt_one_way(FailureKind::ALL, FailureKind::IDS);
        on_the_command_line(&Scheme::ALL);
        on_the_command_line(&PlantKind::ALL);
        on_the_command_line(&ScenarioKind::ALL);
        on_the_command_line(&ThrottleLaw::ALL);
        on_the_command_line(&DisturbanceReading::ALL);
    }

    #[test]
    fn ids_match_up_to_case_and_underscores() {
        assert!(id_matches("imc-i", " IMC_i "));
        assert!(id_matches("paper-step", "paper-step"));
        assert!(!id_matches("paper-step", "paper"));
        assert!(!id_matches("imc-i", "imc-s"));
    }
}
