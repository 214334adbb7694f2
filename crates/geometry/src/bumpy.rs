//! The bumpy wall of §3.2: hemispheres of diameter d fixed to a flat wall at mean spacing s,
//! bumpiness θ ≡ asin[(1 + s/d)/(1 + σ/d)] and contact distance σ̄ ≡ (σ + d)/2.

use crate::GeometryError;
use crate::special::Cap;

/// A bumpy wall (§3.2): its bumpiness θ, the cap of accessible contact points and σ̄/σ.
#[derive(Clone, Debug, PartialEq)]
pub struct BumpyWall {
    cap: Cap,
    sigma_bar_over_sigma: f64,
}

impl BumpyWall {
    /// From hemispheres of diameter `d > 0` at spacing `s ≥ 0` and flow particles of
    /// diameter `sigma > 0`, §3.2: θ = asin[(1 + s/d)/(1 + σ/d)] = asin[(d + s)/(d + σ)],
    /// σ̄ = (σ + d)/2.
    ///
    /// θ is the angle from N to the line of centres of a flow particle resting in the gap
    /// between two hemispheres whose centres are d + s apart (Fig. 3.2); that particle's
    /// centre lies (σ + d) cos θ / 2 above the flat wall.
    ///
    /// # Domain
    /// All three finite, `d, σ > 0`, `s ≥ 0`, with `d + s` and `d + σ` finite; further
    /// * `s ≤ σ`, i.e. the asin argument `(d + s)/(d + σ) ≤ 1` (else no flow particle reaches
    ///   the gap at a definite angle: [`GeometryError::OutOfRange`] with `name = "s"`), and
    /// * `(d + σ) cos θ ≥ σ`, i.e. `s ≤ √(d² + 2dσ) − d`: otherwise a flow particle fits
    ///   between two hemispheres and touches the flat wall, which the model excludes (§3.2,
    ///   "the spacing … is never so great as to allow a flow particle to collide with the flat
    ///   portion of the wall"); error with `name = "s"`. The grazing case (equality) is
    ///   accepted.
    pub fn from_spheres(d: f64, s: f64, sigma: f64) -> Result<BumpyWall, GeometryError> {
        if !(d > 0.0 && d.is_finite()) {
            return Err(GeometryError::OutOfRange {
                name: "d",
                value: d,
                range: "(0, ∞), finite",
            });
        }
        if !(sigma > 0.0 && sigma.is_finite() && (d + sigma).is_finite()) {
            return Err(GeometryError::OutOfRange {
                name: "sigma",
                value: sigma,
                range: "(0, ∞), finite, with d + σ finite",
            });
        }
        if !(s >= 0.0 && (d + s).is_finite()) {
            return Err(GeometryError::OutOfRange {
                name: "s",
                value: s,
                range: "[0, ∞), finite, with d + s finite",
            });
        }
        let arg = (d + s) / (d + sigma);
        if arg > 1.0 {
            return Err(GeometryError::OutOfRange {
                name: "s",
                value: s,
                range: "[0, σ]: the asin argument (1 + s/d)/(1 + σ/d) exceeds 1",
            });
        }
        // cos θ = √((1 − arg)(1 + arg)), without cancellation near arg = 1.
        let cos_theta = ((sigma - s) / (d + sigma) * (1.0 + arg)).sqrt();
        if (d + sigma) * cos_theta < sigma {
            return Err(GeometryError::OutOfRange {
                name: "s",
                value: s,
                range: "[0, √(d² + 2dσ) − d]: a larger gap lets the flow particle touch the flat wall",
            });
        }
        let ratio = 0.5 * (1.0 + d / sigma);
        if !ratio.is_finite() {
            return Err(GeometryError::OutOfRange {
                name: "d",
                value: d,
                range: "(0, ∞) with d/σ finite",
            });
        }
        // asin via atan2 with the accurate cosine: well conditioned near θ = π/2.
        let theta = arg.atan2(cos_theta);
        let cap = Cap::new(theta)?;
        Ok(BumpyWall {
            cap,
            sigma_bar_over_sigma: ratio,
        })
    }

    /// From the bumpiness θ ∈ (0, π/2] alone (§3.2).
    ///
    /// σ̄/σ = (1 + d/σ)/2 is then unknown; it defaults to 1, i.e. **d = σ** (boundary
    /// hemispheres the size of the flow particles, as in the text's examples). Override with
    /// [`BumpyWall::with_sigma_bar_ratio`].
    ///
    /// # Domain
    /// As [`Cap::new`].
    pub fn from_theta(theta: f64) -> Result<BumpyWall, GeometryError> {
        Ok(BumpyWall {
            cap: Cap::new(theta)?,
            sigma_bar_over_sigma: 1.0,
        })
    }

    /// Replaces σ̄/σ = (1 + d/σ)/2 (which enters the velocity-gradient terms of eq. (3.23)).
    ///
    /// # Domain
    /// `ratio > 1/2` and finite (d > 0), else [`GeometryError::OutOfRange`].
    pub fn with_sigma_bar_ratio(self, ratio: f64) -> Result<BumpyWall, GeometryError> {
        if !(ratio > 0.5 && ratio.is_finite()) {
            return Err(GeometryError::OutOfRange {
                name: "sigma_bar_over_sigma",
                value: ratio,
                range: "(1/2, ∞), finite",
            });
        }
        Ok(BumpyWall {
            sigma_bar_over_sigma: ratio,
            ..self
        })
    }

    /// The bumpiness θ, §3.2.
    pub fn theta(&self) -> f64 {
        self.cap.theta()
    }

    /// The accessible cap φ ∈ [0, θ] with its cap functions.
    pub fn cap(&self) -> Cap {
        self.cap.clone()
    }

    /// σ̄/σ = (σ + d)/(2σ), §3.2.
    pub fn sigma_bar_over_sigma(&self) -> f64 {
        self.sigma_bar_over_sigma
    }
}
