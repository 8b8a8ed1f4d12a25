//! A reference solution for verifying a viscous law in either method: the transient plane
//! channel flow (half-width h, no-slip plates, driven from rest by a body force g along the
//! channel) of a generalised Newtonian law with apparent viscosity η(|γ̇|),
//!
//! `ρ ∂u/∂t = ρ g + ∂/∂y (η(|∂u/∂y|) ∂u/∂y)`, `u = 0` at the wall, `∂u/∂y = 0` on the centre line.
//!
//! Solved in 1D by finite volumes on 200 cells over the half-width, backward Euler with the
//! viscosity lagged (three Picard iterations per step), `dt = 2·10⁻⁴ s`: halving both changes
//! the centre speed of the verification channels by < 10⁻⁴ relative (measured when it was
//! written, for the Papanastasiou–Bingham channels of `crates/mpm/tests/bingham_poiseuille.rs`).
//! A regularised law's plug speed differs from the ideal one (Papanastasiou m = 10 at plug
//! fraction 0.8: +40 % at steady state), so a method is held to the law it integrates, this.

/// Centre-line speed (m/s) at `t_end` of the channel of density `rho`, body force `g`,
/// half-width `h`, viscosity `eta(|γ̇|)` (Pa·s; called with 0 in a still fluid).
pub fn centre_speed(rho: f64, g: f64, h: f64, t_end: f64, eta: impl Fn(f64) -> f64) -> f64 {
    let (n, dt) = (200, 2e-4);
    let dy = h / n as f64;
    let mut u = vec![0.0; n + 1];
    for _ in 0..(t_end / dt).round() as usize {
        let mut next = u.clone();
        for _ in 0..3 {
            let faces: Vec<f64> = (0..n)
                .map(|k| eta(((next[k + 1] - next[k]) / dy).abs()))
                .collect();
            // Tridiagonal system for u_1..u_n (u_0 = 0 at the wall; u_n on the centre line
            // has a half cell).
            let (mut a, mut b, mut c, mut d) =
                (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            for i in 1..=n {
                let w = if i == n { 0.5 * dy } else { dy };
                let (el, er) = (faces[i - 1] / dy, if i < n { faces[i] / dy } else { 0.0 });
                let r = i - 1;
                a[r] = if r == 0 { 0.0 } else { -el };
                b[r] = rho * w / dt + el + er;
                c[r] = -er;
                d[r] = rho * w / dt * u[i] + rho * g * w;
            }
            for r in 1..n {
                let f = a[r] / b[r - 1];
                b[r] -= f * c[r - 1];
                d[r] -= f * d[r - 1];
            }
            next[n] = d[n - 1] / b[n - 1];
            for r in (0..n - 1).rev() {
                next[r + 1] = (d[r] - c[r] * next[r + 2]) / b[r];
            }
        }
        u = next;
    }
    u[n]
}

/// The Papanastasiou–Bingham apparent viscosity `μ + τy (1 − e^(−m|γ̇|))/|γ̇|`, its limit
/// `μ + τy m` at rest (the law `bingham` of this crate).
pub fn papanastasiou_viscosity(mu: f64, tau_y: f64, m: f64) -> impl Fn(f64) -> f64 {
    move |rate| {
        if rate > 1e-14 {
            mu + tau_y * (1.0 - (-m * rate).exp()) / rate
        } else {
            mu + tau_y * m
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Newtonian channel: steady u = ρ g h²/(2μ); the start-up decays as e^(−π² μ t/(4 ρ h²))
    /// (first term of the series), so by t = 3 ρ h²/μ it is within 1e-3 of steady; and the
    /// transient value at t₁ = 0.1 ρ h²/μ against the series' first three terms,
    /// u(0,t)/u_s = 1 − (32/π³) Σ (−1)^k/(2k+1)³ e^(−(2k+1)² π² μ t/(4ρh²)). Tolerance 0.5 %.
    #[test]
    fn newtonian_start_up_matches_the_series_solution() {
        for (rho, mu, g, h) in [(1000.0, 20.0, 2.0, 0.1), (1500.0, 5.0, 9.81, 0.05)] {
            let steady = rho * g * h * h / (2.0 * mu);
            let tau = rho * h * h / mu;
            let late = centre_speed(rho, g, h, 3.0 * tau, |_| mu);
            assert!((late / steady - 1.0).abs() < 1e-3, "{late} vs {steady}");
            let t1 = 0.1 * tau;
            let pi = std::f64::consts::PI;
            let series: f64 = (0..3)
                .map(|k: i32| {
                    let j = (2 * k + 1) as f64;
                    (-1f64).powi(k) / j.powi(3) * (-j * j * pi * pi * t1 / (4.0 * tau)).exp()
                })
                .sum();
            let exact = steady * (1.0 - 32.0 / pi.powi(3) * series);
            let early = centre_speed(rho, g, h, t1, |_| mu);
            assert!((early / exact - 1.0).abs() < 5e-3, "{early} vs {exact}");
        }
    }

    /// Papanastasiou–Bingham at m = 1000 s and steady state: the ideal plug speed
    /// ρ g (h − y0)²/(2μ), y0 = τy/(ρg) (Bird, Armstrong & Hassager 1987), within 1 % for
    /// plug fractions 0.2 and 0.5; m = 10 at plug fraction 0.8 is well above it (+40 % at
    /// steady state, the module's point): asserted above +20 %.
    #[test]
    fn bingham_tends_to_the_ideal_plug_speed_as_m_grows() {
        let (rho, mu, g, h) = (1000.0, 20.0, 2.0, 0.1);
        let ideal = |frac: f64| rho * g * (h - frac * h).powi(2) / (2.0 * mu);
        for frac in [0.2, 0.5] {
            let ty = frac * rho * g * h;
            let u = centre_speed(rho, g, h, 3.0, papanastasiou_viscosity(mu, ty, 1000.0));
            assert!(
                (u / ideal(frac) - 1.0).abs() < 0.01,
                "{frac}: {u} vs {}",
                ideal(frac)
            );
        }
        let ty = 0.8 * rho * g * h;
        let u = centre_speed(rho, g, h, 3.0, papanastasiou_viscosity(mu, ty, 10.0));
        assert!(u / ideal(0.8) > 1.2, "{u} vs {}", ideal(0.8));
    }
}
