//! What a trial produced: the contact (theta*, v*, t_c) and the outcome (hit the wall, ground, no contact).

/// The racket met the ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Contact time after hand onset (real time), s.
    pub t_c_s: f64,
    /// Racket angle at contact theta*, rad.
    pub theta_rad: f64,
    /// Hand velocity at contact v*, m/s (real time).
    pub v_m_per_s: f64,
    /// Ball centre at contact X_b(t_c), m.
    pub ball_m: [f64; 2],
    /// Ball velocity just after impact in virtual time (VT Eqs. 3-4, 11), m per virtual s.
    pub ball_out_m_per_s: [f64; 2],
    /// Distance from the pivot along the racket to the contact point (the paper's aS_y), m.
    pub lever_m: f64,
}

/// How a trial ended. A miss is an outcome, not an error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// The racket hit the ball and the ball reached the wall `e_p_m` from the target centre (VT Eq. 5).
    Hit {
        /// The contact.
        contact: Contact,
        /// Distance between the ball's hitting point on the wall and the target centre, m.
        e_p_m: f64,
    },
    /// The ball reached the ground before the wall: after a contact (`Some`) or without one (`None`).
    Ground {
        /// The contact, if the racket met the ball before it fell.
        contact: Option<Contact>,
    },
    /// The trial ended with the ball still in the air and never touched.
    NoContact,
}

impl Outcome {
    /// Points scored (section 2.4): 10/8/6/4/2 for e_p below 0.1/0.2/0.3/0.4/0.5 m, else 0; 0 unless a hit.
    pub fn points(&self) -> u8 {
        match self {
            Outcome::Hit { e_p_m, .. } => points(*e_p_m),
            _ => 0,
        }
    }

    /// The miss distance e_p, m, for a hit.
    pub fn e_p_m(&self) -> Option<f64> {
        match self {
            Outcome::Hit { e_p_m, .. } => Some(*e_p_m),
            _ => None,
        }
    }

    /// The contact, if any.
    pub fn contact(&self) -> Option<&Contact> {
        match self {
            Outcome::Hit { contact, .. } => Some(contact),
            Outcome::Ground { contact } => contact.as_ref(),
            Outcome::NoContact => None,
        }
    }

    /// A short name: `hit`, `ground` or `no_contact`.
    pub fn kind(&self) -> &'static str {
        match self {
            Outcome::Hit { .. } => "hit",
            Outcome::Ground { .. } => "ground",
            Outcome::NoContact => "no_contact",
        }
    }
}

/// Points for a wall hit at distance `e_p_m` (m) from the target centre (section 2.4). NaN scores 0.
pub fn points(e_p_m: f64) -> u8 {
    const BANDS: [(f64, u8); 5] = [(0.1, 10), (0.2, 8), (0.3, 6), (0.4, 4), (0.5, 2)];
    for (limit, p) in BANDS {
        if e_p_m < limit {
            return p;
        }
    }
    0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_follow_the_published_bands() {
        assert_eq!(points(0.0), 10);
        assert_eq!(points(0.0999), 10);
        assert_eq!(points(0.1), 8);
        assert_eq!(points(0.25), 6);
        assert_eq!(points(0.35), 4);
        assert_eq!(points(0.45), 2);
        assert_eq!(points(0.5), 0);
        assert_eq!(points(f64::NAN), 0);
        assert_eq!(Outcome::Ground { contact: None }.points(), 0);
        assert_eq!(Outcome::NoContact.points(), 0);
    }
}
