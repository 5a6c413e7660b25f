//! The conditions the inverse-dynamics experiments run at: the sheet's (wn = 5, the set point
//! (0.6, 0.4, 0)), a second one drawn from a seed (unequal wn per joint, a set point elsewhere
//! with the pen lowered), and a Change Ref in mid-run to a third. The default seed is fixed,
//! so a grade is repeatable and the page's guide shows the same one; an instructor who sets a
//! class seed makes a law keyed to the default numbers fail.

/// The seed `idlab check` and the page's guide use unless told otherwise.
pub const DEFAULT_SEED: u64 = 1;

/// The sheet's wn, rad/s, for every joint.
pub const SHEET_WN: f64 = 5.0;

/// The sheet's set point, m.
pub const SHEET_TARGET: [f64; 3] = [0.6, 0.4, 0.0];

/// The wn a drawn condition takes, rad/s: steps of 0.5, none within 1 of the sheet's 5, so
/// that gains written for wn = 5 show.
const WN_CHOICES: [f64; 8] = [3.5, 4.0, 6.0, 6.5, 7.0, 7.5, 8.0, 8.5];

/// Two drawn wn of one condition differ by at least this, rad/s (so that one joint's wn used
/// for every joint shows).
const WN_APART: f64 = 1.0;

/// A drawn set point's distance from the base, m (inside the reach 0.2 to 1.0 with margin).
const RADIUS_M: (f64, f64) = (0.45, 0.9);

/// A drawn set point's angle from x0, rad.
const ANGLE_RAD: (f64, f64) = (-0.9, 1.2);

/// A drawn set point's pen height, m (the pen lowered 20 to 50 mm, inside its 80 mm travel).
const PEN_Z_M: (f64, f64) = (-0.05, -0.02);

/// A drawn set point is at least this far from the other set points of the draw, m.
const TARGETS_APART_M: f64 = 0.15;

/// When the 1 ms runs change the reference, s: the sheet's transient (wn = 5) has fallen to
/// 0.5 % of its step by 1.5 s. Drawn in steps of a millisecond from this range.
const FAST_CHANGE_S: (f64, f64) = (1.5, 2.0);

/// When the 40 ms runs change the reference, s (a multiple of 40 ms drawn from this range).
const SLOW_CHANGE_S: (f64, f64) = (4.0, 6.0);

/// The most a drawn condition may ask of a joint's speed, as a share of the speed past which
/// the lab's motor cannot brake it. SimTwo clamps the current to +-Imax on every step, so
/// once |qd| > Imax R / (Kb r) even full reverse voltage gives only Imax of braking, and the
/// exact law's own run (the built-in computed torque's) runs away (seed 123456's second
/// condition did: wn 7.5 on a 2 rad step of joint 2). The ideal critically damped step of
/// size e0 peaks at e0 wn / e; a draw whose peak passes this share is drawn again.
const MOTOR_SPEED_SHARE: f64 = 0.5;

/// One condition: wn per joint and the pen's set point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition {
    /// Natural frequency per joint, rad/s (what the script reads as `s.wn`).
    pub wn: [f64; 3],
    /// The pen's set point, m.
    pub target: [f64; 3],
}

impl Condition {
    /// The sheet's: wn = 5 on every joint, the set point (0.6, 0.4, 0).
    pub const SHEET: Condition = Condition {
        wn: [SHEET_WN; 3],
        target: SHEET_TARGET,
    };

    /// As the outputs print it: `wn (4, 6.5, 8) rad/s, set point (0.512, -0.203, -0.031) m`.
    pub fn describe(&self) -> String {
        let wn: Vec<String> = self.wn.iter().map(|w| format!("{w}")).collect();
        let p: Vec<String> = self.target.iter().map(|x| format!("{x:.3}")).collect();
        format!(
            "wn ({}) rad/s, set point ({}) m",
            wn.join(", "),
            p.join(", ")
        )
    }
}

/// Every condition of one grade, drawn from its seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditions {
    /// The seed they were drawn from.
    pub seed: u64,
    /// The sheet's condition (the same for every seed).
    pub sheet: Condition,
    /// The second condition: unequal wn, another set point, from rest at q = 0.
    pub second: Condition,
    /// What Change Ref switches to in mid-run, from the sheet's condition.
    pub changed: Condition,
    /// When the 1 ms runs press Change Ref, s.
    pub fast_change_s: f64,
    /// When the 40 ms runs press Change Ref, s.
    pub slow_change_s: f64,
}

/// splitmix64: a small, well-mixed generator whose numbers are the same on every platform.
struct Draw(u64);

impl Draw {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn between(&mut self, (lo, hi): (f64, f64)) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    fn index(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn wn(&mut self) -> [f64; 3] {
        loop {
            let wn = [(); 3].map(|_| WN_CHOICES[self.index(WN_CHOICES.len())]);
            let apart = (0..3).all(|i| (0..i).all(|j| (wn[i] - wn[j]).abs() >= WN_APART));
            if apart {
                return wn;
            }
        }
    }

    fn target(&mut self, others: &[[f64; 3]]) -> [f64; 3] {
        loop {
            let r = self.between(RADIUS_M);
            let a = self.between(ANGLE_RAD);
            let z = self.between(PEN_Z_M);
            // Millimetres, so that the printed set point is the one graded.
            let round = |x: f64| (x * 1e3).round() / 1e3;
            let p = [round(r * a.cos()), round(r * a.sin()), round(z)];
            let far = others.iter().all(|o| {
                let (dx, dy) = (p[0] - o[0], p[1] - o[1]);
                (dx * dx + dy * dy).sqrt() >= TARGETS_APART_M
            });
            if far {
                return p;
            }
        }
    }
}

/// The lab's SCARA as the experiments run it: its planar geometry, the IK's elbow, the
/// joints' start, and each joint's braking speed Imax R / (Kb r) (rad/s, m/s for the pen).
struct Reach {
    scara: idlab_core::scara_ik::Scara,
    elbow: idlab_core::scara_ik::Elbow,
    q0: [f64; 3],
    braking: [f64; 3],
}

impl Reach {
    fn lab() -> Option<Reach> {
        let robot = idlab_core::presets::scara(idlab_core::Orientation::Horizontal);
        let scara = idlab_core::scara_ik::Scara::from_robot(&robot)?;
        let defaults = idlab_core::lab::scenario::Scenario::default();
        let mut q0 = [0.0; 3];
        for (q, d) in q0.iter_mut().zip(&defaults.q0) {
            *q = *d;
        }
        let mut braking = [f64::INFINITY; 3];
        for (b, link) in braking.iter_mut().zip(robot.links()) {
            let m = &link.motor;
            *b = m.i_max * m.resistance / (m.kb * m.gear_ratio);
        }
        Some(Reach {
            scara,
            elbow: defaults.elbow,
            q0,
            braking,
        })
    }

    fn joints(&self, target: [f64; 3]) -> Option<[f64; 3]> {
        let [x, y, z] = target;
        self.scara.inverse(x, y, z, self.elbow).ok()
    }

    /// Whether the step from `from` to `to`, critically damped at `wn`, keeps every joint
    /// within [`MOTOR_SPEED_SHARE`] of its braking speed.
    fn within(&self, from: [f64; 3], to: [f64; 3], wn: [f64; 3]) -> bool {
        (0..3).all(|k| {
            let peak = (to[k] - from[k]).abs() * wn[k] / core::f64::consts::E;
            peak <= MOTOR_SPEED_SHARE * self.braking[k]
        })
    }

    /// Whether the lab's motors can follow `c` from `from` (joint values), at its own wn
    /// (the 1 ms transients) and at the sheet's (the 40 ms set points).
    fn follows(&self, from: [f64; 3], c: &Condition) -> bool {
        self.joints(c.target)
            .is_some_and(|to| self.within(from, to, c.wn) && self.within(from, to, [SHEET_WN; 3]))
    }
}

impl Conditions {
    /// The conditions of `seed`. A drawn condition the lab's motors could not follow even
    /// under the exact law ([`MOTOR_SPEED_SHARE`]) is drawn again: the second from the
    /// joints' start, the third from the sheet's set point, where Change Ref finds the arm.
    pub fn draw(seed: u64) -> Conditions {
        let mut d = Draw(seed);
        let reach = Reach::lab();
        let from_start = reach.as_ref().map(|r| r.q0);
        let from_sheet = reach.as_ref().and_then(|r| r.joints(SHEET_TARGET));
        let follows = |from: Option<[f64; 3]>, c: &Condition| match (&reach, from) {
            (Some(r), Some(from)) => r.follows(from, c),
            _ => true,
        };
        let second = loop {
            let c = Condition {
                wn: d.wn(),
                target: d.target(&[SHEET_TARGET]),
            };
            if follows(from_start, &c) {
                break c;
            }
        };
        let changed = loop {
            let c = Condition {
                wn: d.wn(),
                target: d.target(&[SHEET_TARGET, second.target]),
            };
            if follows(from_sheet, &c) {
                break c;
            }
        };
        let ms = |x: f64| (x * 1e3).round() / 1e3;
        let fast_change_s = ms(d.between(FAST_CHANGE_S));
        let slow_change_s = (d.between(SLOW_CHANGE_S) / 0.04).round() * 0.04;
        Conditions {
            seed,
            sheet: Condition::SHEET,
            second,
            changed,
            fast_change_s,
            slow_change_s: ms(slow_change_s),
        }
    }

    /// As the outputs print them, one line.
    pub fn describe(&self) -> String {
        format!(
            "seed {}: the sheet's {}; second: {}; Change Ref to {} at t = {} s (1 ms runs) and {} s (40 ms runs)",
            self.seed,
            self.sheet.describe(),
            self.second.describe(),
            self.changed.describe(),
            self.fast_change_s,
            self.slow_change_s
        )
    }
}

impl Default for Conditions {
    fn default() -> Conditions {
        Conditions::draw(DEFAULT_SEED)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bound refuses what ran away under the lab's motor: seed 123456's old second
    /// condition (wn 3.5, 7.5, 6 to (0.408, 0.498, -0.045) m from q = 0), and keeps the same
    /// step taken at wn = 1.
    #[test]
    fn the_motor_bound_refuses_a_step_the_motor_cannot_brake() {
        let reach = Reach::lab().expect("the lab's SCARA");
        let runaway = Condition {
            wn: [3.5, 7.5, 6.0],
            target: [0.408, 0.498, -0.045],
        };
        assert!(!reach.follows(reach.q0, &runaway));
        // The same step at wn = 1 (a peak of e0 / e, under 0.8 rad/s) is followed.
        let slower = Condition {
            wn: [1.0; 3],
            ..runaway
        };
        assert!(reach.within(
            reach.q0,
            reach.joints(slower.target).expect("in reach"),
            slower.wn
        ));
        // Braking speed Imax R / Kb of the lab's motors: 20 A x 0.12 ohm / 0.56 V s.
        assert!((reach.braking[0] - 20.0 * 0.12 / 0.56).abs() < 1e-12);
    }

    /// Each seed draws the same conditions every time; different seeds draw different ones;
    /// every drawn wn keeps its distance from 5 and from the others, every set point lies in
    /// the reach with the pen lowered.
    #[test]
    fn draws_are_repeatable_and_within_their_ranges() {
        assert_eq!(Conditions::draw(7), Conditions::draw(7));
        assert_ne!(Conditions::draw(7).second, Conditions::draw(8).second);
        for seed in 0..200 {
            let c = Conditions::draw(seed);
            assert_eq!(c.sheet, Condition::SHEET);
            for cond in [c.second, c.changed] {
                for k in 0..3 {
                    assert!((cond.wn[k] - SHEET_WN).abs() >= 1.0, "{seed}: {cond:?}");
                    for j in 0..k {
                        assert!((cond.wn[k] - cond.wn[j]).abs() >= WN_APART);
                    }
                }
                let [x, y, z] = cond.target;
                let r = (x * x + y * y).sqrt();
                assert!((0.44..=0.91).contains(&r), "{seed}: {cond:?}");
                assert!((-0.05..=-0.02).contains(&z), "{seed}: {cond:?}");
            }
            let reach = Reach::lab().expect("the lab's SCARA");
            assert!(reach.follows(reach.q0, &c.second), "{seed}: {c:?}");
            let sheet = reach.joints(SHEET_TARGET).expect("the sheet's set point");
            assert!(reach.follows(sheet, &c.changed), "{seed}: {c:?}");
            assert!((1.5..=2.0).contains(&c.fast_change_s));
            let slow = c.slow_change_s / 0.04;
            assert!((slow - slow.round()).abs() < 1e-9 && (4.0..=6.0).contains(&c.slow_change_s));
        }
    }
}
