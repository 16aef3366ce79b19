//! One run's parameters ([`RunParams`]: index, seed, scheme, plant and one
//! value per dispersion axis) and the seeds: SplitMix64 and a run's seed
//! from the campaign's, so that a run depends only on the spec and its
//! index.

use serde::{Deserialize, Serialize};

use crate::campaign::axes::{dispersion_axes, N_AXES};
use crate::design::Scheme;
use crate::flight::PlantKind;

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Seed of run `index` of a campaign with seed `campaign_seed`: a SplitMix64
/// hash of both, so neighbouring runs get unrelated streams.
///
/// # Formula
/// ```text
/// seed_i = splitmix64(splitmix64(campaign_seed) ^ splitmix64(i + 0x5851F42D4C957F2D))
/// ```
pub fn run_seed(campaign_seed: u64, index: u64) -> u64 {
    splitmix64(splitmix64(campaign_seed) ^ splitmix64(index.wrapping_add(0x5851_F42D_4C95_7F2D)))
}

/// Generates [`RunParams`] from the axis list ([`crate::campaign::axes`]).
macro_rules! define_run_params {
    ($( $(#[$doc:meta])* $name:ident : [$lo:expr, $hi:expr] $unit:literal, $default:expr; )*) => {
        /// Parameters of one run (one CSV row's inputs): its index, seed,
        /// scheme and plant, and one value per dispersion axis
        /// ([`crate::campaign::axes`]).
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        pub struct RunParams {
            /// Run index (0-based, the CSV's order).
            pub index: u64,
            /// The run's seed (sensor noise, turbulence).
            pub seed: u64,
            /// Scheme flown.
            pub scheme: Scheme,
            /// Plant flown.
            pub plant: PlantKind,
            $( $(#[$doc])* pub $name: f64, )*
        }

        impl RunParams {
            /// A run with the axis values `v` of one sample, in
            /// [`crate::campaign::spec::Dispersions::axes`]'s order.
            pub fn new(
                index: u64,
                seed: u64,
                scheme: Scheme,
                plant: PlantKind,
                v: &[f64; N_AXES],
            ) -> Self {
                let [$( $name ),*] = *v;
                Self { index, seed, scheme, plant, $( $name, )* }
            }

            /// The axis values, in [`crate::campaign::spec::Dispersions::axes`]'s order.
            pub fn axis_values(&self) -> [f64; N_AXES] {
                [$( self.$name ),*]
            }
        }
    };
}
dispersion_axes!(define_run_params);
