//! Mass properties of a base body with loads (docs/format.md, "Loads").

/// Mass, centre of mass and inertia of a rigid body about its own centre of
/// mass, in the vehicle frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// Mass m, kg.
    pub mass: f64,
    /// Centre of mass (X, Y, Z), m.
    pub centre_of_mass: [f64; 3],
    /// Moment of inertia about the x axis through the centre of mass, kg·m².
    pub jx: f64,
    /// Moment of inertia about the y axis through the centre of mass, kg·m².
    pub jy: f64,
    /// Product of inertia `Dxy = ∫ (x−X)(y−Y) dm`, kg·m².
    pub dxy: f64,
}

impl MassProperties {
    /// A solid box of mass `mass` centred at `centre` with edge lengths
    /// `size` = (a along x, b along y, h along z): its own inertia is
    /// `m(b²+h²)/12`, `m(a²+h²)/12`, and no product of inertia. A size of
    /// zeros is a point mass.
    pub fn solid_box(mass: f64, centre: [f64; 3], size: [f64; 3]) -> Self {
        let [a, b, h] = size;
        MassProperties {
            mass,
            centre_of_mass: centre,
            jx: mass * (b * b + h * h) / 12.0,
            jy: mass * (a * a + h * h) / 12.0,
            dxy: 0.0,
        }
    }

    /// The parts combined into one rigid body: masses add, the centre of
    /// mass is the mass-weighted mean, and each part's inertia is carried to
    /// the combined centre by the parallel-axis theorem in 3-D (vertical
    /// offsets enter Jx and Jy; Dxy gets `m (x−X)(y−Y)`).
    ///
    /// # Panics
    /// If `parts` is empty or the total mass is not positive: validation
    /// guarantees both.
    pub fn combine(parts: &[MassProperties]) -> Self {
        let mass: f64 = parts.iter().map(|part| part.mass).sum();
        assert!(mass > 0.0, "combining parts of total mass {mass}");
        let mut centre = [0.0; 3];
        for part in parts {
            for axis in 0..3 {
                centre[axis] += part.mass * part.centre_of_mass[axis];
            }
        }
        let centre = centre.map(|moment| moment / mass);
        let (mut jx, mut jy, mut dxy) = (0.0, 0.0, 0.0);
        for part in parts {
            let [dx, dy, dz] = [0, 1, 2].map(|axis| part.centre_of_mass[axis] - centre[axis]);
            jx += part.jx + part.mass * (dy * dy + dz * dz);
            jy += part.jy + part.mass * (dx * dx + dz * dz);
            dxy += part.dxy + part.mass * dx * dy;
        }
        MassProperties { mass, centre_of_mass: centre, jx, jy, dxy }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
    }

    #[test]
    fn an_off_centre_box_load_gives_the_textbook_values() {
        // Base: 100 kg at the origin, Jx = 10, Jy = 20, Dxy = 1.
        // Load: a 50 kg box 0.6 × 0.3 × 0.2 m at (0.3, −0.15, 0.3).
        let base = MassProperties { mass: 100.0, centre_of_mass: [0.0; 3], jx: 10.0, jy: 20.0, dxy: 1.0 };
        let load = MassProperties::solid_box(50.0, [0.3, -0.15, 0.3], [0.6, 0.3, 0.2]);
        let combined = MassProperties::combine(&[base, load]);
        // X = 50·0.3/150 = 0.1, Y = 50·(−0.15)/150 = −0.05, Z = 50·0.3/150 = 0.1.
        assert!(close(combined.mass, 150.0));
        assert!(close(combined.centre_of_mass[0], 0.1));
        assert!(close(combined.centre_of_mass[1], -0.05));
        assert!(close(combined.centre_of_mass[2], 0.1));
        // Own box inertia: Jx = 50(0.09+0.04)/12, Jy = 50(0.36+0.04)/12.
        // Offsets: base (−0.1, 0.05, −0.1), load (0.2, −0.1, 0.2).
        let jx = 10.0 + 100.0 * (0.0025 + 0.01) + 50.0 * 0.13 / 12.0 + 50.0 * (0.01 + 0.04);
        let jy = 20.0 + 100.0 * (0.01 + 0.01) + 50.0 * 0.40 / 12.0 + 50.0 * (0.04 + 0.04);
        let dxy = 1.0 + 100.0 * (-0.1 * 0.05) + 50.0 * (0.2 * -0.1);
        assert!(close(combined.jx, jx), "{} vs {jx}", combined.jx);
        assert!(close(combined.jy, jy), "{} vs {jy}", combined.jy);
        assert!(close(combined.dxy, dxy), "{} vs {dxy}", combined.dxy);
        assert!(close(dxy, -0.5));
    }

    #[test]
    fn a_single_part_is_unchanged() {
        let part = MassProperties { mass: 3.0, centre_of_mass: [1.0, 2.0, 3.0], jx: 4.0, jy: 5.0, dxy: -6.0 };
        assert_eq!(MassProperties::combine(&[part]), part);
    }

    #[test]
    fn symmetric_loads_keep_the_centre_and_add_no_product_of_inertia() {
        let base = MassProperties {
            mass: 9000.0,
            centre_of_mass: [0.0, 0.0, 1.0],
            jx: 6600.0,
            jy: 1.21e5,
            dxy: 0.0,
        };
        let front = MassProperties::solid_box(4000.0, [2.6, 0.0, 1.305], [4.9, 1.0, 0.3]);
        let rear = MassProperties::solid_box(4000.0, [-2.6, 0.0, 1.305], [4.9, 1.0, 0.3]);
        let combined = MassProperties::combine(&[base, front, rear]);
        assert!(close(combined.centre_of_mass[0], 0.0) && close(combined.centre_of_mass[1], 0.0));
        assert!(combined.dxy.abs() < 1e-9);
        assert!(combined.jy > 1.21e5 + 2.0 * 4000.0 * 2.6 * 2.6);
    }
}
