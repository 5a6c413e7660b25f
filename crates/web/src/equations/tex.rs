//! What the "Equations" panel typesets (TeX, turned into MathML by KaTeX at build time,
//! `xtask/src/math_prerender.rs`, which compiles this file in as it is: keep it pure data): the SCARA's M, C, phi and B in closed
//! form as the seed writes them, each block with the seed's equation numbers, its matrix of
//! symbols and the definitions of the symbols. The numbers beside them come from
//! [`crate::equations::closed_form`] (the same forms, in Rust) and from the core.

/// The four terms of the model, in the panel's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Term {
    /// M(q) = D(q) + J.
    M,
    /// C(q, qd).
    C,
    /// phi(q).
    Phi,
    /// B.
    B,
}

impl Term {
    /// Every term, in the panel's order.
    pub const ALL: [Term; 4] = [Term::M, Term::C, Term::Phi, Term::B];

    /// The term's short name, in the value spans' `data-term` ("M-1-2", "phi-3").
    pub fn key(self) -> &'static str {
        match self {
            Term::M => "M",
            Term::C => "C",
            Term::Phi => "phi",
            Term::B => "B",
        }
    }

    /// Rows and columns.
    pub fn shape(self) -> (usize, usize) {
        match self {
            Term::Phi => (3, 1),
            _ => (3, 3),
        }
    }

    /// The `data-term` of entry (row, col), 0-based: "M-1-2", or "phi-3" for a vector.
    pub fn entry_key(self, row: usize, col: usize) -> String {
        match self.shape().1 {
            1 => format!("{}-{}", self.key(), row + 1),
            _ => format!("{}-{}-{}", self.key(), row + 1, col + 1),
        }
    }
}

/// One block of the panel: a caption and its formulas.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Block {
    /// What the block shows.
    pub term: Term,
    /// For phi: the vertical arm's (true) or the horizontal one's (false); `None` otherwise.
    pub vertical: Option<bool>,
    /// Caption, plain text.
    pub caption: &'static str,
    /// The formulas, TeX, one display line each.
    pub tex: &'static [&'static str],
}

/// The symbols' meaning, under the blocks (plain text).
pub const LEGEND: &str = "c, s: cos and sin of the angle in the subscript; m_i, l_i, l_ci: \
    link i's mass, length and distance from joint i to its centre of mass; I_zi: its moment of \
    inertia about z through that centre; r_k, J_mk, B_mk, K_mk, K_bk, R_k: joint k's gear ratio \
    and motor (seed section 4.1). Values in SI units at the current q and q-dot.";

/// The panel's blocks, in order: M, C, phi (both arms; the page shows the Vertical cell's), B.
pub const BLOCKS: [Block; 5] = [
    Block {
        term: Term::M,
        vertical: None,
        caption: "Inertia M(q) = D(q) + J (eq. 14, 24)",
        tex: &[
            r"M(q) = \begin{bmatrix} d_{11} + r_1^2 J_{m_1} & d_{12} & 0 \\ d_{12} & d_{22} + r_2^2 J_{m_2} & 0 \\ 0 & 0 & m_3 + r_3^2 J_{m_3} \end{bmatrix}",
            r"d_{11} = m_1 l_{c_1}^2 + m_2 \left(l_1^2 + l_{c_2}^2 + 2 l_1 l_{c_2} c_{q_2}\right) + m_3 \left(l_1^2 + l_2^2 + 2 l_1 l_2 c_{q_2}\right) + I_{z_1} + I_{z_2} + I_{z_3}",
            r"d_{12} = d_{21} = m_2 \left(l_{c_2}^2 + l_1 l_{c_2} c_{q_2}\right) + m_3 \left(l_2^2 + l_1 l_2 c_{q_2}\right) + I_{z_2} + I_{z_3}",
            r"d_{22} = m_2 l_{c_2}^2 + m_3 l_2^2 + I_{z_2} + I_{z_3}, \qquad d_{33} = m_3",
        ],
    },
    Block {
        term: Term::C,
        vertical: None,
        caption: "Coriolis and centrifugal C(q, q\u{307}) (eq. 20, 22)",
        tex: &[
            r"C(q, \dot q) = \begin{bmatrix} h \dot q_2 & h \left(\dot q_1 + \dot q_2\right) & 0 \\ -h \dot q_1 & 0 & 0 \\ 0 & 0 & 0 \end{bmatrix}, \qquad c_{kj} = \sum_{i=1}^{3} c_{ijk}(q) \, \dot q_i",
            r"c_{121} = c_{211} = c_{221} = -c_{112} = h = -\left(m_2 l_1 l_{c_2} + m_3 l_1 l_2\right) s_{q_2}",
        ],
    },
    Block {
        term: Term::Phi,
        vertical: Some(false),
        caption: "Gravity \u{3c6}(q), horizontal arm (eq. 18; Vertical off)",
        tex: &[
            r"\phi(q) = \frac{\partial P}{\partial q} = \begin{bmatrix} 0 \\ 0 \\ -m_3 g \end{bmatrix}, \qquad P = \sum_{i=1}^{3} -g^T o_{c_i} m_i",
        ],
    },
    Block {
        term: Term::Phi,
        vertical: Some(true),
        caption: "Gravity \u{3c6}(q), vertical arm (eq. 18; Vertical on)",
        tex: &[
            r"\phi(q) = \frac{\partial P}{\partial q} = \begin{bmatrix} g \left(m_1 l_{c_1} c_{q_1} + m_2 \left(l_1 c_{q_1} + l_{c_2} c_{q_1+q_2}\right) + m_3 \left(l_1 c_{q_1} + l_2 c_{q_1+q_2}\right)\right) \\ g \, c_{q_1+q_2} \left(m_2 l_{c_2} + m_3 l_2\right) \\ 0 \end{bmatrix}",
        ],
    },
    Block {
        term: Term::B,
        vertical: None,
        caption: "Viscous friction B (eq. 23, 24)",
        tex: &[
            r"B = \begin{bmatrix} B_1 & 0 & 0 \\ 0 & B_2 & 0 \\ 0 & 0 & B_3 \end{bmatrix}, \qquad B_k = r_k^2 \left(B_{m_k} + \frac{K_{b_k} K_{m_k}}{R_k}\right)",
        ],
    },
];

/// The model's equation (eq. 24), above the blocks.
pub const MOTION_TEX: &str =
    r"M(q) \ddot q + C(q, \dot q) \dot q + B \dot q + \phi(q) = u \qquad (24)";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_term_has_a_block_and_phi_one_per_orientation() {
        for term in Term::ALL {
            let blocks: Vec<_> = BLOCKS.iter().filter(|b| b.term == term).collect();
            match term {
                Term::Phi => {
                    let v: Vec<_> = blocks.iter().map(|b| b.vertical).collect();
                    assert_eq!(v, [Some(false), Some(true)]);
                }
                _ => assert_eq!(blocks.len(), 1, "{term:?}"),
            }
        }
    }

    #[test]
    fn entry_keys_name_row_and_column() {
        assert_eq!(Term::M.entry_key(0, 1), "M-1-2");
        assert_eq!(Term::Phi.entry_key(2, 0), "phi-3");
    }

    #[test]
    fn every_formula_balances_its_braces_and_environments() {
        for tex in BLOCKS
            .iter()
            .flat_map(|b| b.tex.iter())
            .chain([&MOTION_TEX])
        {
            let open = tex.matches('{').count();
            assert_eq!(open, tex.matches('}').count(), "{tex}");
            assert_eq!(
                tex.matches(r"\left").count(),
                tex.matches(r"\right").count(),
                "{tex}"
            );
            assert_eq!(
                tex.matches(r"\begin").count(),
                tex.matches(r"\end").count(),
                "{tex}"
            );
        }
    }
}
