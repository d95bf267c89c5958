//! Every number of a validated model, with what it is: the one walk over a
//! model's quantities, for whatever asks where a parameter enters (a
//! sweep's axis and unit, whether a sweep can continue a pencil,
//! `set_parameter`'s bodies to judge again).

use crate::model::{Model, Quantity};

/// What a quantity of a model is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    /// A body's or a load's mass, kg.
    Mass,
    /// A coordinate or a load's size, m.
    Length,
    /// A moment or product of inertia, kg·m².
    Inertia,
    /// A link's stiffness, N/m.
    Stiffness,
    /// A link's damping, N·s/m.
    Damping,
}

impl Role {
    /// The word for it (`mass`, `length`, `inertia`, `stiffness`,
    /// `damping`).
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Mass => "mass",
            Role::Length => "length",
            Role::Inertia => "inertia",
            Role::Stiffness => "stiffness",
            Role::Damping => "damping",
        }
    }

    /// Its SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Role::Mass => "kg",
            Role::Length => "m",
            Role::Inertia => "kg·m²",
            Role::Stiffness => "N/m",
            Role::Damping => "N·s/m",
        }
    }
}

/// Which part of the model a quantity belongs to, by index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Owner {
    /// [`Model::bodies`]`[i]` (its loads' quantities too).
    Body(usize),
    /// [`Model::links`]`[i]`.
    Link(usize),
    /// [`Model::sensors`]`[i]`.
    Sensor(usize),
}

/// One quantity of a model and what it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuantityUse<'a> {
    /// Where it belongs.
    pub owner: Owner,
    /// What it is.
    pub role: Role,
    /// Its value and the parameter it was written as.
    pub quantity: &'a Quantity,
}

impl Model {
    /// Every quantity of the model, bodies (each with its loads) first,
    /// then links and sensors, in the file's order.
    pub fn quantities(&self) -> Vec<QuantityUse<'_>> {
        let mut all = Vec::new();
        for (index, body) in self.bodies.iter().enumerate() {
            let owner = Owner::Body(index);
            let base = &body.base;
            all.push(QuantityUse { owner, role: Role::Mass, quantity: &base.mass });
            all.extend(base.centre_of_mass.iter().map(|quantity| QuantityUse {
                owner,
                role: Role::Length,
                quantity,
            }));
            all.extend([&base.jx, &base.jy, &base.dxy].map(|quantity| QuantityUse {
                owner,
                role: Role::Inertia,
                quantity,
            }));
            for load in &body.loads {
                all.push(QuantityUse { owner, role: Role::Mass, quantity: &load.mass });
                all.extend(load.position.iter().chain(&load.size).map(|quantity| QuantityUse {
                    owner,
                    role: Role::Length,
                    quantity,
                }));
            }
        }
        for (index, link) in self.links.iter().enumerate() {
            let owner = Owner::Link(index);
            all.extend(link.at.iter().map(|quantity| QuantityUse { owner, role: Role::Length, quantity }));
            all.push(QuantityUse { owner, role: Role::Stiffness, quantity: &link.stiffness });
            all.push(QuantityUse { owner, role: Role::Damping, quantity: &link.damping });
        }
        for (index, sensor) in self.sensors.iter().enumerate() {
            let owner = Owner::Sensor(index);
            all.extend(sensor.at.iter().map(|quantity| QuantityUse { owner, role: Role::Length, quantity }));
        }
        all
    }

    /// The quantities written as parameter `name`.
    pub fn parameter_uses(&self, name: &str) -> Vec<QuantityUse<'_>> {
        self.quantities()
            .into_iter()
            .filter(|used| used.quantity.parameter.as_deref() == Some(name))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"Model(
        name: "t",
        parameters: { "m": 10.0, "x": 0.5, "k": 100.0, "damper": 3.0 },
        bodies: [Body(name: "b", dofs: [Bounce, Roll, Pitch], mass: 5.0, centre_of_mass: (0.0, 0.0, 0.0),
            inertia: (jx: 1.0, jy: 1.0), loads: [Load(name: "l", mass: "m", position: ("x", 0.2, 0.0))])],
        links: [
            Link(name: "a", at: ("x", 1.0), upper: "b", lower: Rail(Left), stiffness: "k", damping: "damper"),
            Link(name: "c", at: (-1.0, 1.0), upper: "b", lower: Rail(Left), stiffness: 100.0),
            Link(name: "d", at: (0.0, -1.0), upper: "b", lower: Rail(Right), stiffness: 100.0),
        ],
        sensors: [Point(name: "s", body: "b", at: (0.1, "x"))],
    )"#;

    #[test]
    fn every_quantity_is_walked_once_with_its_role() {
        let (model, _) = Model::from_ron("t", TEXT).expect("valid");
        let all = model.quantities();
        // Body: mass, 3 centre, 3 inertia; load: mass, 3 position, 3 size;
        // links: 2 at + stiffness + damping each; sensor: 2 at.
        assert_eq!(all.len(), 7 + 7 + 3 * 4 + 2);
        let uses = |name: &str| -> Vec<(Owner, Role)> {
            model.parameter_uses(name).iter().map(|used| (used.owner, used.role)).collect()
        };
        assert_eq!(uses("m"), [(Owner::Body(0), Role::Mass)]);
        assert_eq!(uses("k"), [(Owner::Link(0), Role::Stiffness)]);
        assert_eq!(uses("damper"), [(Owner::Link(0), Role::Damping)]);
        assert_eq!(
            uses("x"),
            [
                (Owner::Body(0), Role::Length),
                (Owner::Link(0), Role::Length),
                (Owner::Sensor(0), Role::Length)
            ]
        );
        assert_eq!(Role::Damping.unit(), "N·s/m");
        assert_eq!(Role::Inertia.as_str(), "inertia");
    }
}
