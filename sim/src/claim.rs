//! What a run claims, and a study judges it by, and the claims' default
//! bands.

/// The band of |v − v_d| a velocity claim holds by default, and the band of
/// the speed settling time, m/s.
pub const SPEED_BAND: f64 = 0.05;
/// The band of |θ − θ_d| a velocity claim holds by default, and the band of
/// the heading settling time, rad.
pub const HEADING_BAND: f64 = 0.01;

/// What a run claims, and a study judges it by: the figure's own claim for
/// the built-in scenarios, the `[claim]` table (or its defaults by the
/// controller's kind) for a scenario file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Claim {
    /// |v − v_d| ≤ speed_band and |θ − θ_d| ≤ heading_band at every sample from `from` s on.
    Velocity {
        /// v_d, m/s.
        speed: f64,
        /// θ_d, rad; `None` when the heading is not part of the claim.
        heading: Option<f64>,
        /// From this time on, s.
        from: f64,
        /// m/s.
        speed_band: f64,
        /// rad.
        heading_band: f64,
    },
    /// ρ at the end ≤ `rho_bound` m with |α − α₀| ≤ `pitch_bound` rad
    /// throughout, α₀ the plant's upright pitch (tan α₀ = −c_x/c_z; 0 for
    /// the paper's robot).
    Position {
        /// m.
        rho_bound: f64,
        /// rad.
        pitch_bound: f64,
    },
}

impl Claim {
    /// The claim in words, as written to `robustness.json`.
    #[must_use]
    pub fn describe(&self) -> String {
        match self {
            Claim::Velocity { speed, heading: Some(heading), from, speed_band, heading_band } => format!(
                "|v - {speed}| <= {speed_band} m/s and |theta - {heading}| <= {heading_band} rad at every sample from {from} s on; no fall, divergence or fault"
            ),
            Claim::Velocity { speed, heading: None, from, speed_band, .. } => {
                format!("|v - {speed}| <= {speed_band} m/s at every sample from {from} s on; no fall, divergence or fault")
            }
            Claim::Position { rho_bound, pitch_bound } => format!(
                "rho at the end <= {rho_bound} m and |alpha - alpha_0| <= {pitch_bound} rad throughout (alpha_0 the plant's upright pitch, 0 when c_x = 0); no fall, divergence or fault"
            ),
        }
    }
}
