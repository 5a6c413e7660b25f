//! From a URDF's tree to one serial chain: the root, the moving joints from the base out, and
//! which links move with each of them (fixed joints merged, fixed side branches too).

use std::collections::HashMap;

use urdf_rs::JointType;

use crate::UrdfError;

/// The serial chain a URDF holds, as indices into its `links` and `joints`.
pub(crate) struct Chain {
    /// The root link.
    pub root: usize,
    /// Links in breadth-first order from the root, each with the joint that leads to it
    /// (`None` for the root).
    pub order: Vec<(usize, Option<usize>)>,
    /// The moving joints, base first.
    pub moving: Vec<usize>,
    /// Per body (0: the base, fixed to the root; k: what moving joint k moves), its links.
    pub bodies: Vec<Vec<usize>>,
    /// The tool: the link of the last body farthest (in fixed joints) from its moving joint.
    pub tool: usize,
}

/// Whether a joint moves (those the DH model takes; the others are refused before).
pub(crate) fn moves(kind: &JointType) -> bool {
    matches!(
        kind,
        JointType::Revolute | JointType::Continuous | JointType::Prismatic
    )
}

/// Finds the serial chain of `robot`, or says why it is not one.
pub(crate) fn serial_chain(robot: &urdf_rs::Robot) -> Result<Chain, UrdfError> {
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if by_name.insert(l.name.as_str(), i).is_some() {
            return Err(UrdfError::DuplicateName {
                what: "link",
                name: l.name.clone(),
            });
        }
    }
    let mut joint_names: HashMap<&str, usize> = HashMap::new();
    for (i, j) in robot.joints.iter().enumerate() {
        if joint_names.insert(j.name.as_str(), i).is_some() {
            return Err(UrdfError::DuplicateName {
                what: "joint",
                name: j.name.clone(),
            });
        }
        let kind = match j.joint_type {
            JointType::Floating => Some("floating"),
            JointType::Planar => Some("planar"),
            JointType::Spherical => Some("spherical"),
            _ => None,
        };
        if let Some(kind) = kind {
            return Err(UrdfError::UnsupportedJoint {
                joint: j.name.clone(),
                kind,
            });
        }
        if let Some(m) = &j.mimic {
            return Err(UrdfError::Mimic {
                joint: j.name.clone(),
                of: m.joint.clone(),
            });
        }
    }
    if robot.links.is_empty() {
        return Err(UrdfError::NoMovingJoint);
    }
    let n_links = robot.links.len();
    let mut parent_joint: Vec<Option<usize>> = vec![None; n_links];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n_links];
    for (i, j) in robot.joints.iter().enumerate() {
        let find = |role: &'static str, link: &str| {
            by_name
                .get(link)
                .copied()
                .ok_or_else(|| UrdfError::UnknownLink {
                    joint: j.name.clone(),
                    role,
                    link: link.to_string(),
                })
        };
        let parent = find("parent", &j.parent.link)?;
        let child = find("child", &j.child.link)?;
        if let Some(first) = parent_joint[child] {
            return Err(UrdfError::TwoParents {
                link: j.child.link.clone(),
                first: robot.joints[first].name.clone(),
                second: j.name.clone(),
            });
        }
        parent_joint[child] = Some(i);
        children[parent].push(i);
    }
    let mut roots = (0..n_links).filter(|&l| parent_joint[l].is_none());
    let Some(root) = roots.next() else {
        return Err(UrdfError::Loop {
            link: robot.links[0].name.clone(),
        });
    };
    if let Some(second) = roots.next() {
        return Err(UrdfError::SeveralRoots {
            first: robot.links[root].name.clone(),
            second: robot.links[second].name.clone(),
        });
    }
    let link_of = |name: &str| by_name[name];
    // Breadth first from the root; a link never reached sits on a loop.
    let mut order: Vec<(usize, Option<usize>)> = vec![(root, None)];
    let mut seen = vec![false; n_links];
    seen[root] = true;
    let mut next = 0;
    while next < order.len() {
        let (link, _) = order[next];
        next += 1;
        for &j in &children[link] {
            let child = link_of(&robot.joints[j].child.link);
            if !seen[child] {
                seen[child] = true;
                order.push((child, Some(j)));
            }
        }
    }
    if let Some(l) = (0..n_links).find(|&l| !seen[l]) {
        return Err(UrdfError::Loop {
            link: robot.links[l].name.clone(),
        });
    }
    let mut moving = Vec::new();
    let mut bodies: Vec<Vec<usize>> = vec![Vec::new()];
    let mut tool: (usize, usize);
    let mut link = root;
    loop {
        // `link` and every link fixed to it (through any fixed joints) make one body; at most
        // one moving joint may hang from it.
        let body = bodies.len() - 1;
        tool = (link, 0);
        let mut stack = vec![(link, 0usize)];
        let mut onward: Option<usize> = None;
        while let Some((l, depth)) = stack.pop() {
            bodies[body].push(l);
            if depth > tool.1 {
                tool = (l, depth);
            }
            for &j in children[l].iter().rev() {
                let joint = &robot.joints[j];
                if !moves(&joint.joint_type) {
                    stack.push((link_of(&joint.child.link), depth + 1));
                } else if let Some(first) = onward {
                    return Err(UrdfError::Branch {
                        link: robot.links[link].name.clone(),
                        first: robot.joints[first].name.clone(),
                        second: joint.name.clone(),
                    });
                } else {
                    onward = Some(j);
                }
            }
        }
        let Some(j) = onward else { break };
        moving.push(j);
        bodies.push(Vec::new());
        link = link_of(&robot.joints[j].child.link);
    }
    if moving.is_empty() {
        return Err(UrdfError::NoMovingJoint);
    }
    Ok(Chain {
        root,
        order,
        moving,
        bodies,
        tool: tool.0,
    })
}
