// Gravity compensation only (guide step 4): u = phi(q).
//
// The arm floats where it is left: push it (drag a link on the page) and it stays where it
// was pushed to, in either orientation, because nothing pulls it back to the set point.

fn control(s) {
    s.phi
}
