//! The sentences of Sections II–VI, the appendix, the captions of Figs. 1–7
//! and the rows of Tables I and II, in the order of the paper, as printed.
//!
//! Never "fix" a printed sentence to make a check pass: the OCR's garbles stay,
//! and the assessment's note (or the check's verdict) says how to read them.
//! One-word fragments between two displayed equations ("where", "Therefore",
//! "Hence", "Defining", "=") belong to the equations around them and are not
//! listed. The OCR text holds no Table III.

use super::Assessment::{Checked, NotCheckable};
use super::{Reason, Sentence};

/// Every sentence read, with its checks or the reason it has none.
pub const SENTENCES: &[Sentence] = &[
    Sentence {
        section: "Fig. 1",
        place: "caption",
        printed: r##"Geometric parameters and coordinate systems for the system."##,
        assessment: NotCheckable {
            reason: Reason::Drawing,
            why: r##"names what the drawing shows"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"Referring to Fig. 1, b is distance $OO_w$ , where O is the point midway between the two wheel centers."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines b and O; the derivation puts the wheel centres at +-b from O (eq7.A rests on it)"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"$R$ is the radius of both wheels."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines R"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"The pendulum body parameters have the subscript $b$ , and the wheel parameters have subscript w."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"notation"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"$\mathcal{E}(\mathbf{X}, \mathbf{Y}, \mathbf{Z})$ is an inertial frame."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines the frame E"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"$\mathcal{B}(\mathbf{x_b}, \mathbf{y_b} = \mathbf{y}, \mathbf{z_b})$ is a frame attached to the pendulum body."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines the frame B; its y axis is the axle (y_b = y), as the derivation takes it"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"$\mathcal{V}(x_v, y_v = y, z_v = \mathbf{Z})$ are the vehicle-fixed coordinates."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines the frame V"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"The pitch angle $\alpha$ is $\angle$ (**Z**, **z**<sub>b</sub>), and the vehicle orientation angle $\theta$ equals $\angle(\mathbf{X}, \mathbf{x}_{\mathbf{v}})$ ."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines alpha and theta (their signs are the convention of eq2.energy.1)"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"The center of mass of the pendulum body $G_b$ is at coordinates $OG_b = (c_x, 0, c_z)$ in B."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines c_x and c_z"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"$c_x$ would later be taken as 0 to simplify equations."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"announces a simplification (the general model keeps c_x)"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"$M_b$ is the mass of the pendulum body, and […] is the inertia matrix of the pendulum body about its center of mass $G_b$ in the basis $(\mathbf{x_b}, \mathbf{y_b}, \mathbf{z_b})$ ."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines M_b and the body's inertia; I_xy = I_yz = 0 assumes the body's left-right mirror symmetry (y_b -> -y_b, which also gives the 0 of OG_b = (c_x, 0, c_z)), as the derivation does"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"$I_{xz} = 0$ if we take $c_x = 0$ and assume that the body is symmetric about the $x_b$ axis."##,
        assessment: Checked {
            checks: &["prose.symmetry"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"$[I_{wa}, I_{wd}]$ are the moment of inertia of a wheel about its axis and about a diameter respectively and $M_w$ is its mass."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines I_wa, I_wd and M_w (eq3.energy.2 uses them)"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"$\phi_r$ and $\phi_l$ are the angles of rotation of the right and left wheels, respectively."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines phi_r and phi_l"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"The position vector of point O in $\mathcal E$ is $(x_o, y_o, R)$ ."##,
        assessment: Checked {
            checks: &["eq2.energy.1"],
            note: r##"O at height R is the R of (2)"##,
        },
    },
    Sentence {
        section: "II",
        place: "before (1)",
        printed: r##"The *rotational* kinetic energy of the pendulum body $T_b^R$ and its *translational* kinetic energy are computed as"##,
        assessment: Checked {
            checks: &["II.energy_balance"],
            note: r##"(1) defines the body's energies; the derivation computes them so, and the energy balance checks the equations they give"##,
        },
    },
    Sentence {
        section: "II",
        place: "after (1)",
        printed: r##"The gravitational potential energy of the system is"##,
        assessment: Checked {
            checks: &["eq2.energy.1"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (2)",
        printed: r##"The rotational and translational kinetic energy due to the two wheels can be given by"##,
        assessment: Checked {
            checks: &["eq3.energy.2", "eq3.energy.3"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (3)",
        printed: r##"The configuration variables of the system are initially taken as"##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines q"##,
        },
    },
    Sentence {
        section: "II",
        place: "after (4)",
        printed: r##"The motor-rotor inertial quantities are considered to be negligible compared to those of the wheels."##,
        assessment: NotCheckable {
            reason: Reason::Assumption,
            why: r##"an assumption about the robot: the general model drops it (rotors J_r behind gears N), and the paper model is its case J_r = 0 (regressor.paper_is_general_at_n_1)"##,
        },
    },
    Sentence {
        section: "II",
        place: "after (4)",
        printed: r##"The Lagrangian is therefore $L(\mathbf{q}) =$ $T_B^T + T_B^R + T_w^R + T_w^T - U_B$ ."##,
        assessment: Checked {
            checks: &[
                "eq2.energy.1",
                "eq3.energy.2",
                "eq3.energy.3",
                "II.energy_balance",
            ],
            note: r##"the Lagrangian is the sum of the energies each of these checks"##,
        },
    },
    Sentence {
        section: "II",
        place: "after (4)",
        printed: r##"Using the Euler–Lagrange equations, the equations of motion can then be derived as"##,
        assessment: Checked {
            checks: &["eq6.E", "eq7.A", "eq8.A_times_S"],
            note: r##"(5) is the form the derivation's Euler-Lagrange equations take, with E and A checked"##,
        },
    },
    Sentence {
        section: "II",
        place: "after (5)",
        printed: r##"where $A(q)$ is the nonholonomic constraints matrix derived in the next section."##,
        assessment: Checked {
            checks: &["prose.cross_reference_7"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (5)",
        printed: r##"$\tau$ is the input motor-torque vector given by"##,
        assessment: Checked {
            checks: &["prose.torque_vector"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (6)",
        printed: r##"Note the structure of the fourth row of $E(q)$ which arises because the motors are mounted on the pendulum body."##,
        assessment: Checked {
            checks: &["eq6.E"],
            note: r##"the derivation takes E from the motors' power tau_i (phi_i' - alpha'), torques between body and wheel, which gives the fourth row"##,
        },
    },
    Sentence {
        section: "II",
        place: "after (6)",
        printed: r##"$\lambda$ is the constraint-force vector."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines lambda"##,
        },
    },
    Sentence {
        section: "II",
        place: "after (6)",
        printed: r##"The three nonholonomic constraints due to no-slip can be written as $A(\mathbf{q})_{3\times 6}\mathbf{q} = 0$ , where"##,
        assessment: Checked {
            checks: &["prose.constraints"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (7)",
        printed: r##"The null-space of $A(\mathbf{q})$ is given by the matrix $S(\mathbf{q})$ as"##,
        assessment: Checked {
            checks: &["eq8.S", "eq8.A_times_S"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (8)",
        printed: r##"The vector q has to lie in this null-space, therefore"##,
        assessment: Checked {
            checks: &["eq8.A_times_S"],
            note: r##"OCR: q for q' (the velocity lies in the null space)"##,
        },
    },
    Sentence {
        section: "II",
        place: "after (10)",
        printed: r##"where v is the forward heading speed of the vehicle in the direction $x_v$ ."##,
        assessment: Checked {
            checks: &["eq8.S"],
            note: r##"with (8), x_o' = v cos(theta), y_o' = v sin(theta): v is the speed along x_v"##,
        },
    },
    Sentence {
        section: "II",
        place: "after (10)",
        printed: r##"Next, we follow the standard procedure for the elimination of La- […] grange multipliers $\lambda$ by premultiplication with $S<sup>T</sup>$ to obtain"##,
        assessment: Checked {
            checks: &["eq13.g", "eq13.f2"],
            note: r##"premultiplying by S^T removes A^T lambda because A S = 0 (eq8.A_times_S); the result is checked as (13)"##,
        },
    },
    Sentence {
        section: "II",
        place: "after (11)",
        printed: r##"We note that $\phi_r$ , $\phi_l$ are decoupled entirely from the rest of the state variables and $\phi_r$ , $\phi_l$ can be found uniquely given $v, \dot{\theta}$ from (9)."##,
        assessment: Checked {
            checks: &["prose.wheel_angles"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (11)",
        printed: r##"From a control point of view, we are not interested in these variables and can thus reduce the order of the system by 2."##,
        assessment: Checked {
            checks: &["prose.wheel_angles"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (11)",
        printed: r##"We now define the configuration vector $(\mathbf{q}_r)$ and the state vector $(\mathbf{x})$ as follows:"##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"defines q_r and x"##,
        },
    },
    Sentence {
        section: "II",
        place: "after (11)",
        printed: r##"This results in the last two rows of the $S(q)$ being removed, and we get a truncated matrix $S_r(\mathbf{q_r})_{4 \times 2}$ ."##,
        assessment: Checked {
            checks: &["prose.truncated_s"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (11)",
        printed: r##"Another simplification can be obtained by assuming that the body is symmetric about the $x<sub>b</sub>$ axis."##,
        assessment: Checked {
            checks: &["prose.symmetry"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (11)",
        printed: r##"This implies that $I_{xz} = 0$ and $c_x = 0$ ."##,
        assessment: Checked {
            checks: &["prose.symmetry"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (11)",
        printed: r##"The input-affine form is then given by"##,
        assessment: Checked {
            checks: &["eq13.g", "eq13.f1", "eq13.f2"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (13)",
        printed: r##"We partition $g(x)$ and $f(x)$ in the following way for future derivations:"##,
        assessment: Checked {
            checks: &["eq15.f1"],
            note: "",
        },
    },
    Sentence {
        section: "II",
        place: "after (15)",
        printed: r##"The detailed expressions for $g(x)$ and $f_2(x)$ have been provided in the Appendix."##,
        assessment: NotCheckable {
            reason: Reason::Layout,
            why: r##"points to the appendix (its expressions are checked as (80)-(89))"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (15)",
        printed: r##"This section is devoted to study of the strong accessibility condition and the feedback linearization of the system, either full or partial."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"what the section sets out to do"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (15)",
        printed: r##"The strong accessibility condition [2] is defined as follows."##,
        assessment: NotCheckable {
            reason: Reason::Literature,
            why: r##"the definition of strong accessibility, cited from [2]"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (16)",
        printed: r##"where the notation $\langle \cdots \rangle$ denotes a distribution."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"notation"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (16)",
        printed: r##"If the dimension of C is $n$ , then the system […] is *strongly accessible*."##,
        assessment: NotCheckable {
            reason: Reason::Literature,
            why: r##"the accessibility theorem, cited from [2]"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (17)",
        printed: r##"Regarding the *largest feedback linearizable subsystem*, we refer to the construction in [1]."##,
        assessment: NotCheckable {
            reason: Reason::Literature,
            why: r##"the construction of [1]"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (17)",
        printed: r##"Consider the following sets and distributions:"##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"introduces (18)-(19)"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (19)",
        printed: r##"where $[G_f, G_{i-1}] = \{[X, Y], \forall X \in G_f, Y \in G_{i-1}\}, \overline{G}_{i-1}$ means the involutive closure of $G_{i-1}$ , $ad_f^ig = [f, ad_f^{i-1}g]$ , while $ad_f^1g =$ $[f, g]$ ."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"notation of (19)"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (19)",
        printed: r##"Based on these definitions, compute the following integers:"##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"introduces (20)-(22)"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (22)",
        printed: r##"Then, it follows that $r_1 \geq r_2 \geq \cdots$ and the maximum relative degree that one can achieve for the system (17) is $r_1 + r_2 + \cdots \leq n$ ."##,
        assessment: Checked {
            checks: &["eq22.max_relative_degree", "eq31.r"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (22)",
        printed: r##"Before computing these distributions and integers for $f, g_1, g_2$ given in the last section and the Appendix, we will apply a feedback law in order to simplify the input vector fields as much as possible."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"what the next step does"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (22)",
        printed: r##"Since the fifth and sixth coordinates of $g_1$ and $g_2$ are equal, while the seventh is the same but with a different sign, we suggest the feedback law"##,
        assessment: Checked {
            checks: &["prose.input_symmetry"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (23)",
        printed: r##"Here, $G_{\alpha}$ and $D_{\alpha}$ are as defined in the Appendix."##,
        assessment: NotCheckable {
            reason: Reason::Layout,
            why: r##"points to the appendix ((80) and (81) are checked)"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (23)",
        printed: r##"Therefore, the new input vector fields are (we use the same notation for the new input vector fields)"##,
        assessment: Checked {
            checks: &["eq24_25.fields"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (27)",
        printed: r##"Clearly, $G_0 = \langle g_1, g_2 \rangle$ has dimension 2."##,
        assessment: Checked {
            checks: &["III.dim_G0"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (27)",
        printed: r##"It is a straightforward computation to see $[g_1, g_2]=0$ , from where we infer that $G_0$ is involutive or, equivalently, $G_0 = \overline{G}_0$ ."##,
        assessment: Checked {
            checks: &["III.g1_g2"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (27)",
        printed: r##"This involutivity property is useful to see the equality"##,
        assessment: Checked {
            checks: &["III.g1_g2", "eq28.dim_G1"],
            note: r##"[f + g, h] = [f, h] + [g, h] with [g, h] in G0 when G0 is involutive"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (27)",
        printed: r##"After Lie bracket computations, we have"##,
        assessment: Checked {
            checks: &["eq28.f_g1", "eq28.f_g2", "eq28.dim_G1"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (28)",
        printed: r##"where $\alpha_i$ and $\beta_j$ are certain nonzero functions that depend on the state variables."##,
        assessment: Checked {
            checks: &["eq28.f_g1", "eq28.f_g2"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (28)",
        printed: r##"This distribution is not involutive since"##,
        assessment: Checked {
            checks: &["eq28.g1_f_g1"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (28)",
        printed: r##"where $\gamma_5$ , $\gamma_6$ are functions depending on the state variables."##,
        assessment: Checked {
            checks: &["eq28.g1_f_g1"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (28)",
        printed: r##"Let us remark that the dimension of $\langle g_1, [g_1, [f, g_1]] \rangle = 2$ ."##,
        assessment: Checked {
            checks: &["III.dim_g1_bracket"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (28)",
        printed: r##"This is the reason why $[g_1, [f, g_1]] \notin G_1$ ."##,
        assessment: Checked {
            checks: &["III.dim_g1_bracket"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (30)",
        printed: r##"$\tilde{G}_1$ is still not involutive since $[\eta_3, [f, g_1]] \notin \tilde{G}_1$ ."##,
        assessment: Checked {
            checks: &["III.closure"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (30)",
        printed: r##"It can be seen that the distribution on the right-hand side is not involutive because $[\eta_3, [\eta_3, [f, g_1]]]$ is not in that distribution."##,
        assessment: Checked {
            checks: &["III.closure"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (30)",
        printed: r##"This implies that $\overline{G}_1 = \Re^7$ ."##,
        assessment: Checked {
            checks: &["III.strong_accessibility"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (30)",
        printed: r##"Since $\overline{G}_1 \subset \mathcal{C} \subset \Re^7$ , it follows that $C = \mathbb{R}^{7}$ and, hence, the system is strongly accessible."##,
        assessment: Checked {
            checks: &["III.strong_accessibility"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (30)",
        printed: r##"On the other hand […] has dimension 4."##,
        assessment: Checked {
            checks: &["eq28.dim_G1"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (30)",
        printed: r##"Therefore, the integers $r_i$ , $i > 0$ in (20) and (21) are"##,
        assessment: Checked {
            checks: &["eq31.r"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (31)",
        printed: r##"There is no need to compute more of these integers since they are positive and nonincreasing."##,
        assessment: Checked {
            checks: &["prose.r_nonincreasing"],
            note: "",
        },
    },
    Sentence {
        section: "III",
        place: "after (31)",
        printed: r##"Finally, the controllability indices $K_j$ , $j \geq$ 1 in (22) are $K_1 = #{r_i \geq 1, \forall i \geq 0} = 2, K_2 = #{r_i \geq 2, \forall i \geq 1}$ $0 = 2, K_3 = \frac{4}{r_i} \geq 3, \forall i \geq 0 = 0.$"##,
        assessment: Checked {
            checks: &["III.K"],
            note: r##"OCR: the set-builder braces # { } are garbled ('4/r_i')"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (31)",
        printed: r##"As before, there is no need to compute more of these indices because successive ones vanish."##,
        assessment: Checked {
            checks: &["III.K"],
            note: r##"OCR: the set-builder braces # { } are garbled ('4/r_i')"##,
        },
    },
    Sentence {
        section: "III",
        place: "after (31)",
        printed: r##"Summarizing, the largest feedback linearizable subsystem for the system has dimension 4."##,
        assessment: Checked {
            checks: &["eq22.max_relative_degree", "IV.relative_degrees"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (31)",
        printed: r##"In this section, we partially feedback-linearize the system."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"what the section sets out to do"##,
        },
    },
    Sentence {
        section: "IV",
        place: "after (31)",
        printed: r##"Using a feedback law and a change of variables, we write the system as two chains of integrators, one for each input, plus three nonlinear equations which represents the internal dynamics of the system."##,
        assessment: Checked {
            checks: &[
                "eq43.z1",
                "eq43.z2",
                "eq44.z3",
                "eq44.z4",
                "IV.internal_dynamics",
            ],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (31)",
        printed: r##"By definition [9], the inputs do not appear explicitly in the internal dynamics equations."##,
        assessment: NotCheckable {
            reason: Reason::Literature,
            why: r##"the definition of internal dynamics, cited from [9]"##,
        },
    },
    Sentence {
        section: "IV",
        place: "after (31)",
        printed: r##"We shall find two variables whose relative degrees together match the maximum relative degree found in the previous section."##,
        assessment: Checked {
            checks: &["IV.relative_degrees"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (31)",
        printed: r##"Later on, three new variables $\phi_1$ , $\phi_2$ , $\phi_3$ will be obtained such that they are independent of the variables, whose relative degree is two, and their derivatives."##,
        assessment: Checked {
            checks: &["eq42.jacobian_det"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (31)",
        printed: r##"It is not difficult to see that both $x_3 = \theta$ and $x_4 = \alpha$ have relative degree 2."##,
        assessment: Checked {
            checks: &["IV.relative_degrees"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (31)",
        printed: r##"Their equations are"##,
        assessment: Checked {
            checks: &["eq32.chains"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (32)",
        printed: r##"In order to convert (32) into two chains of integrators, a new feedback law is applied"##,
        assessment: Checked {
            checks: &["eq33_34.feedback"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (34)",
        printed: r##"After this feedback law, the input-vector fields become"##,
        assessment: Checked {
            checks: &["eq35.g1_bar", "eq35.g2_bar"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (35)",
        printed: r##"and the drift vector field becomes"##,
        assessment: Checked {
            checks: &["eq36.f_bar"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (36)",
        printed: r##"where the terms $f_2[1], f_2[2], f_2[3]$ are as defined in the Appendix."##,
        assessment: NotCheckable {
            reason: Reason::Layout,
            why: r##"points to the appendix (f2 is checked as (87)-(89))"##,
        },
    },
    Sentence {
        section: "IV",
        place: "after (36)",
        printed: r##"For the operational range of $\alpha \in (-\pi/2, \pi/2), g_1[5] > 0$ unconditionally."##,
        assessment: Checked {
            checks: &["V.g1_5_positive"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (36)",
        printed: r##"In order to obtain the three remaining coordinates of the change of variables, the condition […] must be fulfilled."##,
        assessment: Checked {
            checks: &["eq37_41.annihilated"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (37)",
        printed: r##"Moreover, the gradients of $\phi_1, \phi_2, \phi_3$ must be linearly independent of the gradients of the coordinates already chosen $(x_3, x_7, x_4, x_5)$ ."##,
        assessment: Checked {
            checks: &["eq42.jacobian_det"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (37)",
        printed: r##"Let us write $\nabla \phi_i = (a_1, a_2, a_3, a_4, a_5, a_6, a_7)$ ."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"notation"##,
        },
    },
    Sentence {
        section: "IV",
        place: "after (37)",
        printed: r##"The orthogonality condition (37) implies"##,
        assessment: Checked {
            checks: &["eq38_39.gradient"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (38)",
        printed: r##"Equation (38) is satisfied if one takes"##,
        assessment: Checked {
            checks: &["eq38_39.gradient"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (39)",
        printed: r##"for some nonzero $\lambda$ which could be in general a function of x."##,
        assessment: Checked {
            checks: &["eq38_39.gradient"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (39)",
        printed: r##"Note that the terms $g_1[5], g_1[6]$ are functions of $x_4$ only."##,
        assessment: Checked {
            checks: &["prose.g1_of_alpha"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (39)",
        printed: r##"For integrability, the following conditions must be also satisfied:"##,
        assessment: Checked {
            checks: &["eq40.integrability"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (40)",
        printed: r##"while $a_1, a_2, a_3$ can be chosen as desired."##,
        assessment: Checked {
            checks: &["eq40.integrability"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (40)",
        printed: r##"Therefore, one feasible choice for the remaining coordinates is"##,
        assessment: Checked {
            checks: &["eq37_41.annihilated"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (41)",
        printed: r##"All of the these can be verified to satisfy (38) and (40)."##,
        assessment: Checked {
            checks: &["eq38_39.gradient", "eq40.integrability"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (41)",
        printed: r##"Summarizing, the change of coordinates is given by"##,
        assessment: Checked {
            checks: &["eq42.jacobian_det"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (42)",
        printed: r##"Note that $g_1[5], g_1[6]$ are now functions of $\alpha = z_3$ only."##,
        assessment: Checked {
            checks: &["prose.g1_of_alpha"],
            note: "",
        },
    },
    Sentence {
        section: "IV",
        place: "after (42)",
        printed: r##"Using the change of variables (42) and the feedback law (33)–(34), the equations of the system become"##,
        assessment: Checked {
            checks: &[
                "eq43.z1", "eq43.z2", "eq44.z3", "eq44.z4", "eq45.z5", "eq45.z6", "eq45.z7",
            ],
            note: r##"OCR: (43) loses its dots (z1' = z2, z2' = w1)"##,
        },
    },
    Sentence {
        section: "IV",
        place: "after (45)",
        printed: r##"where $f_2[1], f_2[2], f_2[3], g_1[5], g_1[6]$ are understood to be written in terms of z."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"notation"##,
        },
    },
    Sentence {
        section: "IV",
        place: "after (45)",
        printed: r##"Note that inputs are explicitly absent from the last three equations, and they therefore represent the internal dynamics."##,
        assessment: Checked {
            checks: &["IV.internal_dynamics"],
            note: "",
        },
    },
    Sentence {
        section: "V",
        place: "after (45)",
        printed: r##"The results from the sections above can be used to design a nonlinear controller which can track specified reference heading speed $v$ and vehicle orientation $\theta$ ; these are denoted as $v_d$ and $\theta_d$ , respectively."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"what the controller is for"##,
        },
    },
    Sentence {
        section: "V",
        place: "after (45)",
        printed: r##"The controller makes sure that $\alpha \in A_s = \{|\alpha| < \alpha_m < \pi/2\}$ for a given $\alpha_m > 0$ ."##,
        assessment: Checked {
            checks: &["eq51.barrier", "prose.fig4.conservative"],
            note: r##"the law keeps alpha_r in A_s (eq51.barrier); that alpha stays there too is what the simulated runs show"##,
        },
    },
    Sentence {
        section: "V",
        place: "after (45)",
        printed: r##"Note that this is a physically meaningful problem because, using these reference commands, one can safely follow a motion plan."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"why the problem matters"##,
        },
    },
    Sentence {
        section: "V",
        place: "after (45)",
        printed: r##"The essential idea is to use the pitch angle $\alpha$ as a "gas pedal" for the vehicle and use it to accelerate and decelerate until the specified speed is attained."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"the design idea (its premise, alpha f_ss > 0, is eq55.sign)"##,
        },
    },
    Sentence {
        section: "V",
        place: "after (45)",
        printed: r##"The following should be noted."##,
        assessment: NotCheckable {
            reason: Reason::Layout,
            why: r##"introduces the notes"##,
        },
    },
    Sentence {
        section: "V",
        place: "after (45)",
        printed: r##"1) $\alpha(t_0) \in A_s$ should be assured before starting the controller at time $t_0$ ."##,
        assessment: NotCheckable {
            reason: Reason::Advice,
            why: r##"a precondition for using the controller"##,
        },
    },
    Sentence {
        section: "V",
        place: "after (45)",
        printed: r##"2) Referring to (26) and (27), we see that $g_1[5] > 0, g_1[6] < 0$ if $\alpha \in (-\pi/2, \pi/2)$ which is its operating range."##,
        assessment: Checked {
            checks: &["V.g1_5_positive", "V.g1_6_negative"],
            note: "",
        },
    },
    Sentence {
        section: "V",
        place: "after (45)",
        printed: r##"The limiting case is when the pendulum body pitches forward or backward such that it is horizontal."##,
        assessment: Checked {
            checks: &["prose.horizontal_limit"],
            note: "",
        },
    },
    Sentence {
        section: "V",
        place: "after (45)",
        printed: r##"Thus, making sure that $\alpha(t) \in A_s, t>$ $t_0$ , ensures safe operation."##,
        assessment: Checked {
            checks: &["V.g1_5_positive", "V.g1_6_negative"],
            note: "",
        },
    },
    Sentence {
        section: "V",
        place: "after (45)",
        printed: r##"First, the dependence of the acceleration v on $\alpha$ is derived"##,
        assessment: Checked {
            checks: &["eq46.speed", "eq48.speed_rate"],
            note: r##"OCR: 'the acceleration v' is v' (the dot is lost)"##,
        },
    },
    Sentence {
        section: "V",
        place: "after (46)",
        printed: r##"Plugging these in the last of (45), we obtain"##,
        assessment: Checked {
            checks: &["eq47.gamma"],
            note: "",
        },
    },
    Sentence {
        section: "V",
        place: "after (47)",
        printed: r##"Differentiating (46) and substituting expressions from (47), one obtains"##,
        assessment: Checked {
            checks: &["eq48.speed_rate"],
            note: "",
        },
    },
    Sentence {
        section: "V",
        place: "after (48)",
        printed: r##"Now the basic idea is to have $\theta = \theta_d$ , $\dot{\theta} = 0$ and $\alpha = \alpha_r$ , $\dot{\alpha} = 0$ , where $\alpha_r$ is yet unspecified."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"the design idea; the references it names are tracked by (50) (eq50.lower_level)"##,
        },
    },
    Sentence {
        section: "V",
        place: "after (48)",
        printed: r##"This control is actually simple to achieve due to the linear structure in the $\theta$ system given by (43) and in the $\alpha$ system of (44)."##,
        assessment: Checked {
            checks: &["eq43.z1", "eq44.z3"],
            note: r##"(43) and (44) are chains of integrators, so linear"##,
        },
    },
    Sentence {
        section: "V",
        place: "after (48)",
        printed: r##"Having achieved this, in the steady state $\alpha = 0, \dot{\theta} = 0$ and the acceleration expression from (48) can be written as"##,
        assessment: Checked {
            checks: &["prose.steady_state_49"],
            note: "",
        },
    },
    Sentence {
        section: "V",
        place: "after (49)",
        printed: r##"Note that, in the steady state, $w_2 = 0$ because it is used to control only the $\alpha$ system and $\alpha = \alpha_r$ ."##,
        assessment: Checked {
            checks: &["prose.steady_state_49"],
            note: "",
        },
    },
    Sentence {
        section: "V",
        place: "after (49)",
        printed: r##"Expressions for $f_{21}^{\alpha}$ and $f_{22}^{\alpha}$ are given in the Appendix and are marked by underbraces."##,
        assessment: Checked {
            checks: &["eq49.f_ss", "eq87.f21_alpha", "eq88.f22_alpha"],
            note: "",
        },
    },
    Sentence {
        section: "V",
        place: "after (49)",
        printed: r##"The function $f_{ss}(\alpha)$ is plotted in Fig. 2."##,
        assessment: Checked {
            checks: &["prose.fig2.sign"],
            note: "",
        },
    },
    Sentence {
        section: "V",
        place: "after (49)",
        printed: r##"One observes that $f_{ss}(\alpha)$ is monotonic and odd in the range $\alpha \in$ $(-\pi/2, \pi/2)$ ."##,
        assessment: Checked {
            checks: &["V.f_ss_monotone", "V.f_ss_odd"],
            note: "",
        },
    },
    Sentence {
        section: "V",
        place: "after (49)",
        printed: r##"Also, for a considerable range of $\alpha$ 's near zero, the behavior is linear."##,
        assessment: Checked {
            checks: &["prose.f_ss_linear"],
            note: "",
        },
    },
    Sentence {
        section: "V",
        place: "after (49)",
        printed: r##"We can now construct a two-layer controller: a higher level controller with slower dynamics for setting $\alpha_r$ and a lower level controller with much faster dynamics for tracking $\alpha_r$ and $\theta_d$ using controls $w_2$ and $w_1$ , respectively."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"the design of the two levels"##,
        },
    },
    Sentence {
        section: "V",
        place: "after (49)",
        printed: r##"The lower level controller is easy to design due to the linear structure of $(43)$ and $(44)$ ."##,
        assessment: Checked {
            checks: &["eq43.z1", "eq44.z3"],
            note: "",
        },
    },
    Sentence {
        section: "V-A",
        place: "after (49)",
        printed: r##"One can choose"##,
        assessment: Checked {
            checks: &["eq50.lower_level"],
            note: "",
        },
    },
    Sentence {
        section: "V-A",
        place: "after (50)",
        printed: r##"The gain constants ( $k_q, k_q, k_a$ , $k_a$ ) should be high enough to ensure subsecond convergence."##,
        assessment: Checked {
            checks: &["prose.subsecond"],
            note: r##"OCR: (k_q, k_q, k_a, k_a) for (k_qv, k_q, k_av, k_a)"##,
        },
    },
    Sentence {
        section: "V-A",
        place: "after (50)",
        printed: r##"To get the actual motor torques, one has to apply the reverse feedback laws $\mathbf{w} \to \mathbf{v} \to \tau/\mathbf{u}$ ."##,
        assessment: Checked {
            checks: &["eq33_34.feedback"],
            note: "",
        },
    },
    Sentence {
        section: "V-A",
        place: "after (50)",
        printed: r##"This controller tracks $\hat{\theta}_d$ , $\alpha_r$ while taking $\hat{\theta}$ , $\alpha$ to 0 in steady state."##,
        assessment: Checked {
            checks: &["prose.lower_level_rest"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (50)",
        printed: r##"This controller $C_h$ has slower dynamics and assumes that the lower level controller $C_l$ is able to track its reference $\alpha_r$ "fast enough.""##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"the design assumption of the two levels (the simulated runs are where it is tested)"##,
        },
    },
    Sentence {
        section: "V-B",
        place: "after (50)",
        printed: r##"$C_h$ also has to make sure that $\alpha_r \in A_s$ for a given $\alpha_m \in (0, \pi/2)$ ."##,
        assessment: Checked {
            checks: &["eq51.barrier"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (50)",
        printed: r##"It has to then vary $\alpha_r$ to track the specified desired heading speed $v_d$ ."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"what the higher level is for"##,
        },
    },
    Sentence {
        section: "V-B",
        place: "after (50)",
        printed: r##"However, for $c_z = 0$ , this approach cannot be used as $\alpha_r$ has no effect on the steady-state forward acceleration."##,
        assessment: Checked {
            checks: &["V.f_ss_vanishes_for_c_z_zero"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (50)",
        printed: r##"Consider the Lyapunov function"##,
        assessment: Checked {
            checks: &["eq51.barrier"],
            note: "",
        },
    },
    Sentence {
        section: "Fig. 2",
        place: "caption",
        printed: r##"$f_{ss}(\alpha_r)$ plotted for $\alpha_r \in (-\pi/2, \pi/2)$ , for different values of $c_z$ ."##,
        assessment: Checked {
            checks: &["prose.fig2.sign"],
            note: "",
        },
    },
    Sentence {
        section: "Fig. 2",
        place: "caption",
        printed: r##"Negative $c_z$ curves are shown in dotted lines."##,
        assessment: NotCheckable {
            reason: Reason::Drawing,
            why: r##"a line style of the drawing (what the negative-c_z curves do is prose.fig2.sign)"##,
        },
    },
    Sentence {
        section: "Fig. 2",
        place: "caption",
        printed: r##"The arrow denotes the direction of increase of $c_z$ ."##,
        assessment: NotCheckable {
            reason: Reason::Drawing,
            why: r##"an arrow of the drawing"##,
        },
    },
    Sentence {
        section: "Fig. 2",
        place: "caption",
        printed: r##"$c_z$ values vary from $-0.75R$ to 10R, where R is the radius of the wheels."##,
        assessment: Checked {
            checks: &["prose.fig2.sign"],
            note: "",
        },
    },
    Sentence {
        section: "Fig. 2",
        place: "caption",
        printed: r##"For $c_z = 0$ , $f_{ss}(\alpha_r) \equiv 0$ and $\alpha_r$ has no effect on the steady-state forward acceleration."##,
        assessment: Checked {
            checks: &["V.f_ss_vanishes_for_c_z_zero"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (52)",
        printed: r##"Substituting $(49)$ into $(52)$ , one gets"##,
        assessment: Checked {
            checks: &["eq53.lyapunov_rate"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (53)",
        printed: r##"This suggests the control law"##,
        assessment: Checked {
            checks: &["eq54.rate_law"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (54)",
        printed: r##"Note the following properties of $f_{ss}$ , the first of which is due to the fact that the function is odd:"##,
        assessment: Checked {
            checks: &["eq55.sign", "eq56.limit"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (56)",
        printed: r##"Substituting $(54)$ into $(53)$ , one obtains"##,
        assessment: Checked {
            checks: &["eq57.lyapunov_decrease"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (57)",
        printed: r##"On using LaSalle's invariant set theorem and properties (55) and (56), one deduces that the system converges to"##,
        assessment: Checked {
            checks: &["eq58.limit_set"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"This can be seen by setting the control law defined by (54) to zero and putting $\alpha_r$ to zero."##,
        assessment: Checked {
            checks: &["eq58.limit_set"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"Also, as $\alpha_r(t_0) \in A_s$ , and the Lyapunov function is nonincreasing under the control law, the reference pitch angle $\alpha_r$ cannot go out of $A_s$ due to the barrier offered by the first term in $V_{\Sigma}$ ."##,
        assessment: Checked {
            checks: &["eq51.barrier", "eq57.nonpositive"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"The dynamics of this controller can be slowed down by adjusting the gains $k_r, k_v$ ."##,
        assessment: Checked {
            checks: &["prose.gains_slow"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"The stability proofs of these controllers apply in their respective time-scales only."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"the scope of the proofs: a caveat, not a property"##,
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"Hence, one would like to make sure that the higher level controller is activated only when the lower level controller has converged."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"the design intention that follows from it"##,
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"One approach to accomplish this would be to apply it in a discrete fashion every $\delta t$ milliseconds, where $\delta t$ is greater than the stabilization time for the lower level linear controller."##,
        assessment: NotCheckable {
            reason: Reason::Unshown,
            why: r##"an approach the paper describes but does not simulate"##,
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"Another effective approach of making the dynamics of $\alpha_r$ slower than that of the actual pitch angle $\alpha$ is to multiply the right-hand side of (54) by $e^{-\hat{k}|\alpha|}$ , $\hat{k} \gg 1$ ."##,
        assessment: Checked {
            checks: &["prose.pitch_rate_factor"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"The rationale of this is that, as long as the real pitch rate is high, $\alpha_r$ remains small, i.e., $\alpha_r$ remains almost constant until the lower level controller catches up."##,
        assessment: Checked {
            checks: &["prose.pitch_rate_factor"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"Both approaches work, […] though we present simulation results of the second approach only because it automatically adjusts to any changes in the time-constant of the lower level controller."##,
        assessment: NotCheckable {
            reason: Reason::Unshown,
            why: r##"'both approaches work': the paper shows simulations of the second only"##,
        },
    },
    Sentence {
        section: "Table I",
        place: "title and first row",
        printed: r##"TABLE I SIMULATION PARAMETERS $M_h$ 35.00 $\overline{\text{Kg}}$"##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: r##"OCR: M_h for M_b, and a bar over Kg"##,
        },
    },
    Sentence {
        section: "Table I",
        place: "row 1",
        printed: r##"$M_{\rm m}$ 5 Κg"##,
        assessment: Checked {
            checks: &["prose.table_i", "prose.table_i.wheel"],
            note: r##"OCR: M_m for M_w"##,
        },
    },
    Sentence {
        section: "Table I",
        place: "row 2",
        printed: r##"R. 0.25 m"##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: "",
        },
    },
    Sentence {
        section: "Table I",
        place: "row 3",
        printed: r##"$c_{\alpha}$ R. 3R m"##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: r##"OCR: c_alpha for c_z, 'R. 3R' for R, 3R"##,
        },
    },
    Sentence {
        section: "Table I",
        place: "row 4",
        printed: r##"h 0.20 m"##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: r##"OCR: h for b"##,
        },
    },
    Sentence {
        section: "Table I",
        place: "row 5",
        printed: r##"$I_{xx}$ 2.1073 $Kg$ $m2$"##,
        assessment: Checked {
            checks: &["prose.table_i", "prose.table_i.body"],
            note: "",
        },
    },
    Sentence {
        section: "Table I",
        place: "row 6",
        printed: r##"$I_{yy}$ 1.8229 $Kg$ $m^2$"##,
        assessment: Checked {
            checks: &["prose.table_i", "prose.table_i.body"],
            note: "",
        },
    },
    Sentence {
        section: "Table I",
        place: "row 7",
        printed: r##"$I_{zz}$ 0.6490 $Kg$ $m^2$"##,
        assessment: Checked {
            checks: &["prose.table_i", "prose.table_i.body"],
            note: "",
        },
    },
    Sentence {
        section: "Table I",
        place: "row 8",
        printed: r##"$I_{wa}$ 0.1563 $Kg$ $m2$"##,
        assessment: Checked {
            checks: &["prose.table_i", "prose.table_i.wheel"],
            note: "",
        },
    },
    Sentence {
        section: "Table I",
        place: "row 9",
        printed: r##"$I_{wd}$ 0.0781 $K$ g $m^2$"##,
        assessment: Checked {
            checks: &["prose.table_i", "prose.table_i.wheel"],
            note: "",
        },
    },
    Sentence {
        section: "Table I",
        place: "row 10",
        printed: r##"$\alpha_m$ $\pi/9, \pi/4$ rad"##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: "",
        },
    },
    Sentence {
        section: "Table I",
        place: "row 11",
        printed: r##"$k_q$ 100 N/rad"##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: "",
        },
    },
    Sentence {
        section: "Table I",
        place: "row 12",
        printed: r##"$k_{av}$ 5 N/(rad/s)"##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: r##"OCR: the first k_av is k_qv (the table has k_av twice; the heading loop's rate gain)"##,
        },
    },
    Sentence {
        section: "Table I",
        place: "row 13",
        printed: r##"$k_a$ 1000 N/rad"##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: "",
        },
    },
    Sentence {
        section: "Table I",
        place: "row 14",
        printed: r##"$k_{av}$ 50 N/(rad/s)"##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: "",
        },
    },
    Sentence {
        section: "Table I",
        place: "row 15",
        printed: r##"$k_{r}$ 20 N/rad"##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: "",
        },
    },
    Sentence {
        section: "Table I",
        place: "row 16",
        printed: r##"$k_v$ $10/\alpha_m^4$ N/(rad/s)"##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: "",
        },
    },
    Sentence {
        section: "Table I",
        place: "row 17",
        printed: r##"$\hat{k}$ 100 s/rad"##,
        assessment: Checked {
            checks: &["prose.table_i", "prose.pitch_rate_factor"],
            note: "",
        },
    },
    Sentence {
        section: "Fig. 3",
        place: "caption",
        printed: r##"Comparison of responses to a stop command $v_d = 0, \theta_d = \pi/6 =$ 0.52 for $c_z = R$ and $c_z = 3R$ with $\alpha_m = \pi/9 = 20^\circ$ ."##,
        assessment: Checked {
            checks: &["prose.fig3.setup"],
            note: "",
        },
    },
    Sentence {
        section: "Fig. 3",
        place: "caption",
        printed: r##"The initial speed $v(t_0)=1$ m/s and initial angles were $\theta(t_0)=0, \alpha(t_0) = \pi/18 \equiv 10^\circ$ ."##,
        assessment: Checked {
            checks: &["prose.fig3.setup"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"*Remark on Internal Dynamics:* We can note from the internal dynamics (41) that $\phi_1$ and $\phi_2$ correspond to the $x_o, y_o$ Cartesian coordinates, respectively."##,
        assessment: Checked {
            checks: &["eq37_41.annihilated"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"The third internal dynamics varible $\phi_3$ is clearly a linear combination of the forward heading speed v and $\dot{\alpha}$ , according to the third term of (41), where the scaling factors $g_1[5]$ and $g_1[6]$ are bounded functions of $\alpha$ ."##,
        assessment: Checked {
            checks: &["prose.phi3"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"For the velocity controller, $\phi_1 = x_o, \phi_2 = y_o$ will not be bounded."##,
        assessment: Checked {
            checks: &["prose.positions"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"This is to be expected because one is controlling velocity, not position."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"why the positions are not controlled"##,
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"However, as $v$ is bounded, because it is a controlled state, $x_o, y_o$ will also be bounded."##,
        assessment: Checked {
            checks: &["prose.positions"],
            note: "",
        },
    },
    Sentence {
        section: "V-B",
        place: "after (58)",
        printed: r##"Similarly, as both v and $\alpha$ are controlled, $\phi_3$ , which is a linear combination, will remain bounded."##,
        assessment: Checked {
            checks: &["prose.phi3"],
            note: r##"OCR: 'v and alpha' is v and alpha' (phi3 combines v and alpha')"##,
        },
    },
    Sentence {
        section: "V-C",
        place: "after (58)",
        printed: r##"For the simulations, the values taken are listed in Table I."##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: "",
        },
    },
    Sentence {
        section: "V-C",
        place: "after (58)",
        printed: r##"Fig. 3 shows the response of a stop command $v_d = 0$ for nonzero high initial speed and pitch."##,
        assessment: Checked {
            checks: &["prose.fig3.setup"],
            note: "",
        },
    },
    Sentence {
        section: "V-C",
        place: "after (58)",
        printed: r##"In addition, the vehicle is commanded to stop at orientation $\theta_d = \pi/6$ rads."##,
        assessment: Checked {
            checks: &["prose.fig3.setup"],
            note: "",
        },
    },
    Sentence {
        section: "V-C",
        place: "after (58)",
        printed: r##"The responses for two values of $c_z$ are […] compared."##,
        assessment: Checked {
            checks: &["prose.fig3.setup"],
            note: "",
        },
    },
    Sentence {
        section: "Fig. 4",
        place: "caption",
        printed: r##"Comparison of responses to a step command $v_d = 7$ m/s, $\theta_d = \pi/6$ = 0.52 for $\alpha_m=\pi/9\equiv 20^\circ,$ and $\alpha_m=\pi/4\equiv 45^\circ.$"##,
        assessment: Checked {
            checks: &["prose.fig4.setup"],
            note: "",
        },
    },
    Sentence {
        section: "Fig. 4",
        place: "caption",
        printed: r##"The initial speed $v(t_0)=$ 0 m/s and initial angles were $\theta(t_0)=0, \alpha(t_0)=0.$"##,
        assessment: Checked {
            checks: &["prose.fig4.setup"],
            note: "",
        },
    },
    Sentence {
        section: "V-C",
        place: "after (58)",
        printed: r##"A higher $c_z$ shows higher oscillation amplitudes in v before settling down."##,
        assessment: Checked {
            checks: &["prose.fig3.oscillation"],
            note: "",
        },
    },
    Sentence {
        section: "V-C",
        place: "after (58)",
        printed: r##"The controller was able to stop the vehicle in about 15 s."##,
        assessment: Checked {
            checks: &["prose.fig3.stop_time"],
            note: "",
        },
    },
    Sentence {
        section: "V-C",
        place: "after (58)",
        printed: r##"The simulation is for illustration only and, in a real system, the controller parameters should be adjusted to halt the system sooner for safety reasons."##,
        assessment: NotCheckable {
            reason: Reason::Advice,
            why: r##"advice for a real system"##,
        },
    },
    Sentence {
        section: "V-C",
        place: "after (58)",
        printed: r##"Fig. 4 shows the result of specifying a step command for a high speed $v_d = 7$ m/s and $\theta_d = \pi/6$ rads from zero initial speed, pitch, and orientation for two different pitch-limits $\alpha_m$ ."##,
        assessment: Checked {
            checks: &["prose.fig4.setup"],
            note: "",
        },
    },
    Sentence {
        section: "V-C",
        place: "after (58)",
        printed: r##"Note that the controller follows the limits rather conservatively."##,
        assessment: Checked {
            checks: &["prose.fig4.conservative"],
            note: "",
        },
    },
    Sentence {
        section: "V-C",
        place: "after (58)",
        printed: r##"A higher $\alpha_m$ leads to quicker acceleration but also more oscillation in $v$ and hence the settling time is increased."##,
        assessment: Checked {
            checks: &["prose.fig4.higher_limit"],
            note: "",
        },
    },
    Sentence {
        section: "VI",
        place: "after (58)",
        printed: r##"In this section, a controller is designed to stabilize the coordinates of the point O (Fig. […] 1) $(x_o, y_o)$ to the origin of $\mathcal E$ using smooth feedback control."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"what the section sets out to do"##,
        },
    },
    Sentence {
        section: "VI",
        place: "after (58)",
        printed: r##"The correct final orientation of the robot is not achieved using this control: however, this can be easily achieved by an in-place rotation using the linear subsystem (43) and the previously derived nonlinear feedback equations (33) and (23), once the desired position has been stabilized."##,
        assessment: Checked {
            checks: &["prose.in_place_rotation"],
            note: "",
        },
    },
    Sentence {
        section: "VI",
        place: "after (58)",
        printed: r##"The issue of stabilization of nonholonomic mobile robots has been studied extensively in the literature (see, e.g., [10] and [11])."##,
        assessment: NotCheckable {
            reason: Reason::Literature,
            why: r##"about the literature"##,
        },
    },
    Sentence {
        section: "VI",
        place: "after (58)",
        printed: r##"A stabilization of a nonholonomic system in configuration space is usually not possible by a continuously differentiable, time-invariant state-feedback law, as pointed out by Brockett [12]."##,
        assessment: NotCheckable {
            reason: Reason::Literature,
            why: r##"Brockett's theorem, cited from [12]"##,
        },
    },
    Sentence {
        section: "VI",
        place: "after (58)",
        printed: r##"This applies to the system under study as it violates a necessary condition stated in Brockett's theorem."##,
        assessment: Checked {
            checks: &["prose.brockett"],
            note: "",
        },
    },
    Sentence {
        section: "VI",
        place: "after (58)",
        printed: r##"In this section, we take the approach of Astolfi [11], wherein a coordinate transform changes the continuous system to a discontinuous one, whereupon a continuous stabilizing state-feedback can be obtained."##,
        assessment: Checked {
            checks: &["eq70.domain"],
            note: r##"the discontinuity Astolfi's coordinates introduce is at rho = 0"##,
        },
    },
    Sentence {
        section: "VI",
        place: "after (58)",
        printed: r##"As in [11], a Cartesian-to-polar coordinate transform is used."##,
        assessment: NotCheckable {
            reason: Reason::Literature,
            why: r##"the method of [11]"##,
        },
    },
    Sentence {
        section: "VI",
        place: "after (58)",
        printed: r##"To stabilize to the origin of $\mathcal{E}$ , polar coordinates are used as illustrated in Fig. 5."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"introduces the polar coordinates"##,
        },
    },
    Sentence {
        section: "VI",
        place: "after (58)",
        printed: r##"The configuration of the system and its time-derivative can now be expressed as"##,
        assessment: Checked {
            checks: &["eq59.rho_rate", "eq60.polar_kinematics"],
            note: "",
        },
    },
    Sentence {
        section: "VI",
        place: "after (60)",
        printed: r##"$\nu$ is as defined in (10)."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"notation"##,
        },
    },
    Sentence {
        section: "Fig. 5",
        place: "caption",
        printed: r##"Top view of the vehicle at zero pitch, depicting the polar coordinates."##,
        assessment: NotCheckable {
            reason: Reason::Drawing,
            why: r##"names what the drawing shows"##,
        },
    },
    Sentence {
        section: "Fig. 6",
        place: "caption",
        printed: r##"Plot of $f_{ss}(\alpha_r, \theta)$ as a function of $\alpha_r$ for five different values of $\theta$ ."##,
        assessment: Checked {
            checks: &["prose.fig6.f_max", "VI.f_ss_range_grows"],
            note: r##"OCR: theta for theta' (the curves are for five yaw rates)"##,
        },
    },
    Sentence {
        section: "Fig. 6",
        place: "caption",
        printed: r##"The specified maximum allowable pitch angle $\alpha_{\text{max}}$ is marked by vertical lines."##,
        assessment: NotCheckable {
            reason: Reason::Drawing,
            why: r##"marks of the drawing"##,
        },
    },
    Sentence {
        section: "Fig. 6",
        place: "caption",
        printed: r##"The intersection of these lines with the curve for $\theta = 0$ is marked by the points $\pm f_{\rm max}$ ."##,
        assessment: Checked {
            checks: &["prose.fig6.f_max"],
            note: "",
        },
    },
    Sentence {
        section: "VI-A",
        place: "after (60)",
        printed: r##"In (49) and Fig. 2, the expression for the steady-state heading acceleration was found assuming that the angular speeds $\theta$ and $\alpha$ have already gone to zero."##,
        assessment: Checked {
            checks: &["prose.steady_state_61"],
            note: "",
        },
    },
    Sentence {
        section: "VI-A",
        place: "after (60)",
        printed: r##"Now, we also consider the effect of nonzero $\dot{\theta}$ ."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"what the subsection considers (the OCR drops theta' from its heading)"##,
        },
    },
    Sentence {
        section: "VI-A",
        place: "after (60)",
        printed: r##"The pitch angular speed $\alpha$ is still considered to be negligibly small, due to the selection of the control law."##,
        assessment: Checked {
            checks: &["prose.steady_state_61"],
            note: "",
        },
    },
    Sentence {
        section: "VI-A",
        place: "after (60)",
        printed: r##"Now the expression in $(49)$ is modified as"##,
        assessment: Checked {
            checks: &["eq61.f_ss"],
            note: "",
        },
    },
    Sentence {
        section: "VI-A",
        place: "after (61)",
        printed: r##"The expressions for $f_{21}^{\alpha}$ , $f_{21}^{\theta}$ , $f_{22}^{\alpha}$ , $f_{22}^{\theta}$ are given in the Appendix and are marked with underbraces."##,
        assessment: Checked {
            checks: &["eq61.f_ss", "eq87.f21_theta_dot", "eq88.f22_theta_dot"],
            note: r##"OCR: f21^theta, f22^theta for f21^theta', f22^theta'"##,
        },
    },
    Sentence {
        section: "VI-A",
        place: "after (61)",
        printed: r##"Equation (61) is plotted as a function of its arguments in Fig. 6."##,
        assessment: Checked {
            checks: &["prose.fig6.f_max", "VI.f_ss_range_grows"],
            note: "",
        },
    },
    Sentence {
        section: "VI-A",
        place: "after (61)",
        printed: r##"$f_{\rm ss}(\alpha_r, \theta)$ is seen to *increase* in range as the absolute value of $\theta$ increases."##,
        assessment: Checked {
            checks: &["VI.f_ss_range_grows"],
            note: r##"OCR: theta for theta'"##,
        },
    },
    Sentence {
        section: "VI-A",
        place: "after (61)",
        printed: r##"The function retains its *odd* property."##,
        assessment: Checked {
            checks: &["V.f_ss_odd"],
            note: "",
        },
    },
    Sentence {
        section: "VI-A",
        place: "after (61)",
        printed: r##"These properties will be made use of in the controller design."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"what follows"##,
        },
    },
    Sentence {
        section: "VI-A",
        place: "after (61)",
        printed: r##"The position controller is again a two-level controller."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"the design"##,
        },
    },
    Sentence {
        section: "VI-A",
        place: "after (61)",
        printed: r##"A higher level controller controls the $\theta$ system of (43) and determines a reference pitch angle $\alpha_r(t)$ ."##,
        assessment: Checked {
            checks: &["eq62.yaw_law", "eq63.pitch_reference"],
            note: "",
        },
    },
    Sentence {
        section: "VI-A",
        place: "after (61)",
        printed: r##"This is then followed by a faster lower level controller which operates on the $\alpha$ system, (44)."##,
        assessment: Checked {
            checks: &["eq79.lower_level"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (61)",
        printed: r##"This controller is designed using two propositions."##,
        assessment: NotCheckable {
            reason: Reason::Layout,
            why: r##"introduces the propositions"##,
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (61)",
        printed: r##"*Proposition 1:* Let $V_{\Sigma}(\mathbf{p})$ be a potential field such that it is lower bounded and does not explicitly depend on $\alpha$ ."##,
        assessment: Checked {
            checks: &["eq65.lower_bound", "eq67.rate"],
            note: r##"the two requirements on V_Sigma, used by the proof"##,
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (61)",
        printed: r##"On using a control law of the form"##,
        assessment: Checked {
            checks: &["eq62.yaw_law"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (62)",
        printed: r##"and setting the reference pitch angle $\alpha_r$ as the solution of"##,
        assessment: Checked {
            checks: &["eq63.pitch_reference"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (63)",
        printed: r##"$(k_w > 0, k_v > 0)$ , the wheeled inverted pendulum mobile robot will converge to a manifold defined by"##,
        assessment: Checked {
            checks: &[
                "eq64.manifold",
                "eq69.decrease",
                "eq71.invariant_yaw",
                "eq72.invariant_speed",
            ],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (64)",
        printed: r##"*Proof:* Consider a scalar function"##,
        assessment: Checked {
            checks: &["eq65.lower_bound"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (65)",
        printed: r##"where $V_{\Sigma}(\mathbf{p})$ is lower bounded as mentioned before."##,
        assessment: Checked {
            checks: &["eq65.lower_bound"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (65)",
        printed: r##"For this higher level controller, one assumes that $\alpha$ is negligible, therefore $v = v_{ss}$ = $f_{ss}$ and therefore (61) can be used."##,
        assessment: Checked {
            checks: &["prose.proof_steady"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (65)",
        printed: r##"On differentiating V with respect to time and substituting $(43)$ and $(60)$ , one gets"##,
        assessment: Checked {
            checks: &["eq66.rate", "eq67.rate"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (67)",
        printed: r##"As mentioned before, $V_{\Sigma}$ is chosen not to have any explicit dependence on $\alpha$ ."##,
        assessment: Checked {
            checks: &["eq67.rate", "eq68.rate"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (67)",
        printed: r##"Equation (67) then can be expanded as"##,
        assessment: Checked {
            checks: &["eq68.rate"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (68)",
        printed: r##"On substitution of the proposed control law (63) in the above, one gets"##,
        assessment: Checked {
            checks: &["eq69.decrease"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (69)",
        printed: r##"V is lower bounded as $V_{\Sigma}$ is assumed to be lower bounded."##,
        assessment: Checked {
            checks: &["eq65.lower_bound"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (69)",
        printed: r##"V has been shown to be negative semidefinite."##,
        assessment: Checked {
            checks: &["eq69.decrease"],
            note: r##"OCR: V for V' (its rate is what is semidefinite)"##,
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (69)",
        printed: r##"Consider the system-state to lie in the set"##,
        assessment: Checked {
            checks: &["eq70.domain"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (70)",
        printed: r##"Using the invariant set theorem [9], the system will converge to"##,
        assessment: Checked {
            checks: &[
                "eq71.invariant_yaw",
                "eq72.invariant_speed",
                "eq73.reference_pitch",
            ],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (73)",
        printed: r##"This can be seen by setting the control laws given by (63) and (62) to zero and substituting zeros for v and $\dot{\theta}$ ."##,
        assessment: Checked {
            checks: &["eq71.invariant_yaw", "eq72.invariant_speed"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (73)",
        printed: r##"Equation (72) gives an equilibrium invariant set which is the same as the set $M$ in the proposition."##,
        assessment: Checked {
            checks: &["eq64.manifold"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (73)",
        printed: r##"Now remains the task of finding a suitable $V_{\Sigma}$ ."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"what remains to be done"##,
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (73)",
        printed: r##"Since $f_{\text{ss}}(\alpha_r, \theta)$ 0) is bounded by $f_{\text{max}}$ as shown in Fig. 6, $V_{\Sigma}$ has to be such that the control law (63) is realizable."##,
        assessment: Checked {
            checks: &["prose.fig6.f_max"],
            note: r##"OCR: 'theta) 0)' for theta' = 0"##,
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (73)",
        printed: r##"Also, one needs to make sure that the invariant set M consists of $\rho = 0$ so that the desired position stabilization to the origin is achieved."##,
        assessment: Checked {
            checks: &["VI.rest_points_of_74"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (73)",
        printed: r##"*Proposition 2:* Consider the candidate function"##,
        assessment: Checked {
            checks: &["eq74.lower_bound"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (74)",
        printed: r##"Then the requirements of Proposition 1 are satisfied and, additionally, the invariant set M consists of $\rho = 0, \alpha_r = 0, \nu = 0$ ."##,
        assessment: Checked {
            checks: &[
                "eq74.lower_bound",
                "VI.rest_points_of_74",
                "eq73.reference_pitch",
            ],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (74)",
        printed: r##"*Proof:* As $\rho^2 \ge 0$ and $|\cos(\theta - \phi)| \le 1$ , $V_{\Sigma}$ is lower bounded by 0."##,
        assessment: Checked {
            checks: &["eq74.lower_bound"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (74)",
        printed: r##"Substituting $(74)$ into $(71)$ , one obtains"##,
        assessment: Checked {
            checks: &["eq75.yaw_gradient"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (75)",
        printed: r##"Substituting $(74)$ into $(72)$ , one obtains"##,
        assessment: Checked {
            checks: &["eq76.radial_gradient"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (76)",
        printed: r##"Equation (75) is satisfied if either $\rho = 0$ or if $\theta - \phi = n\pi$ ."##,
        assessment: Checked {
            checks: &["VI.rest_points_of_74"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (76)",
        printed: r##"1) If $\rho = 0$ , (76) is also satisfied."##,
        assessment: Checked {
            checks: &["VI.rest_points_of_74"],
            note: r##"at rho = 0 the angle phi is undefined (eq70.domain)"##,
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (76)",
        printed: r##"2) If $\theta \phi = n\pi$ , (76) is only satisfied if $\rho = 0$ ."##,
        assessment: Checked {
            checks: &["VI.rest_points_of_74"],
            note: r##"OCR: 'theta phi' is theta - phi"##,
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (76)",
        printed: r##"This is because $3\cos^2(\theta - \phi) + 2\sigma \cos(\theta - \phi) - 1 \neq 0$ for $(\theta - \phi) = n\pi$ , if $\sigma > 1$ ."##,
        assessment: Checked {
            checks: &["VI.rest_points_of_74"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (76)",
        printed: r##"In any case, our objective of converging to $\rho = 0$ is satisfied."##,
        assessment: Checked {
            checks: &["VI.rest_points_of_74"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (76)",
        printed: r##"Furthermore, (63) now amounts to finding a value of $\alpha_r$ such that"##,
        assessment: Checked {
            checks: &["VI.eq63_with_74"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (76)",
        printed: r##"Once a maximum allowed pitch $\alpha_{\text{max}}$ is decided, Fig. 6 shows that $|f_{\rm ss}(\alpha_r, \theta = 0)| \le f_{\rm max}$ ."##,
        assessment: Checked {
            checks: &["prose.fig6.f_max"],
            note: r##"OCR: theta = 0 for theta' = 0"##,
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (76)",
        printed: r##"Due to the asymptotic convergence of $\rho$ to 0, one expects it to be a decaying function of time, with some initial oscillations due to nonzero initial velocities."##,
        assessment: Checked {
            checks: &["prose.fig7.rho"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (76)",
        printed: r##"One can therefore decide on a value $\rho_m > \rho(t_0)$ such that $\rho_m > \rho(t), t > t_0$ ."##,
        assessment: Checked {
            checks: &["prose.fig7.rho"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (76)",
        printed: r##"Equation (77) always has a feasible $|\alpha_r| \leq \alpha_{\text{max}}$ as a solution for $v = 0$ , if"##,
        assessment: Checked {
            checks: &["VI.gain_condition"],
            note: r##"'Equation (77)' names the unnumbered equation above (77); (77) is the condition"##,
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (78)",
        printed: r##"It can be shown that this maximum value $\Xi_m$ occurs at the boundary $(\xi = \pm 1)$ or at $\xi_m = -(\sigma^2 + 1)/2\sigma$ if $|\xi_m| \leq 1$ ."##,
        assessment: Checked {
            checks: &["eq78.critical_point", "VI.xi_m_outside"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (78)",
        printed: r##"For a given $\sigma$ , this maximum value can be precomputed, e.g., for $\sigma = 2$ , $\Xi_m = 2 \rho_m$ ."##,
        assessment: Checked {
            checks: &["VI.xi_m_for_sigma_2"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (78)",
        printed: r##"We can now choose the gain $K_{\Sigma} \ge f_{\max}/\Xi_m$ to always ensure a feasible solution $|\alpha_r| \le \alpha_{\text{max}}$ for $v = 0$ ."##,
        assessment: Checked {
            checks: &["VI.gain_condition"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (78)",
        printed: r##"$f_{\text{max}}$ was computed assuming $\theta = 0$ ."##,
        assessment: NotCheckable {
            reason: Reason::Definition,
            why: r##"says how f_max is defined (OCR: theta for theta')"##,
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (78)",
        printed: r##"For nonzero $\hat{\theta}$ , Fig. 6 shows that the available range of $|f_{ss}|$ is actually *higher* and, therefore, a feasible $\alpha_r$ can still be found."##,
        assessment: Checked {
            checks: &["VI.f_ss_range_grows"],
            note: r##"OCR: theta-hat for theta'"##,
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (78)",
        printed: r##"The leeway between $\Xi_m$ and the actual value of the function on the right-hand side of (78) can be used to compute a feasible value of $k_v$ for nonzero heading speeds."##,
        assessment: Checked {
            checks: &["VI.zero_speed_gain_feasible"],
            note: "",
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (78)",
        printed: r##"This means that the value of $k_v \geq 0$ can potentially change from its nominal positive value if the nominal value is not feasible at a given time-instant."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"the design of k_v's reduction"##,
        },
    },
    Sentence {
        section: "VI-B",
        place: "after (78)",
        printed: r##"Note that $k_v = 0$ is guaranteed to be feasible so an iterative reduction of $k<sub>v</sub>$ in case of infeasibility is bound to find a solution for any value of $v$ ."##,
        assessment: Checked {
            checks: &["VI.zero_speed_gain_feasible"],
            note: "",
        },
    },
    Sentence {
        section: "VI-C",
        place: "after (78)",
        printed: r##"This controller is designed to give a subsecond convergence to the desired $\alpha_r$ set by the higher level controller."##,
        assessment: Checked {
            checks: &["prose.subsecond_position"],
            note: "",
        },
    },
    Sentence {
        section: "VI-C",
        place: "after (78)",
        printed: r##"Using the linear subsystem $(44)$ , this can be achieved by"##,
        assessment: Checked {
            checks: &["eq79.lower_level"],
            note: "",
        },
    },
    Sentence {
        section: "VI-C",
        place: "after (79)",
        printed: r##"The gain constants $(k_{av}, k_a)$ should be sufficiently high to ensure subsecond convergence."##,
        assessment: Checked {
            checks: &["prose.subsecond_position"],
            note: "",
        },
    },
    Sentence {
        section: "VI-C",
        place: "after (79)",
        printed: r##"To get the actual motor torques one has to apply the reverse nonlinear feedback laws $w \rightarrow v \rightarrow \tau/u$ ."##,
        assessment: Checked {
            checks: &["eq33_34.feedback"],
            note: "",
        },
    },
    Sentence {
        section: "VI-C",
        place: "after (79)",
        printed: r##"*Remark on Internal Dynamics:* Clearly, as the controller guarantees asymptotic convergence of the polar coordinate $\rho = \sqrt{x_o^2 + y_o^2}$ to 0, […] both $\phi_1 = x_o$ and $\phi_2 = y_o$ converge to 0."##,
        assessment: Checked {
            checks: &["VI.rest_points_of_74", "eq59.rho_rate"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "title",
        printed: r##"TABLE II MODIFIED/ADDITIONAL SIMULATION PARAMETERS"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 1",
        printed: r##"$c_z$ 2R m"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 2",
        printed: r##"$k_a$ 828.42 N/rad"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 3",
        printed: r##"$k_{av}$ 46.05 N/(rad/s)"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 4",
        printed: r##"$k_w$ 0.2 N/(rad/s)"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 5",
        printed: r##"$k_v$ nominal 0.6 N/(m/s)"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 6",
        printed: r##"$\epsilon$ 0.001 rad/s"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 7",
        printed: r##"$\alpha_{\max}$ $\pi/36$ rad $(5^o)$"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 8",
        printed: r##"$\alpha(t_0)$ 0 rad"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 9",
        printed: r##"$\dot{\alpha}(t_0)$ 0 rad/s"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 10",
        printed: r##"$v(t_0)$ 0.25 m/s"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 11",
        printed: r##"$\theta(t_0)$ 0 rad"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 12",
        printed: r##"$\phi(t_0)$ - $\pi/3$ rad"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "Table II",
        place: "row 13",
        printed: r##"$(t_0)$ 2.5 m"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: r##"OCR: the symbol rho is lost"##,
        },
    },
    Sentence {
        section: "Table II",
        place: "row 14",
        printed: r##"$\theta(t_0)$ $0.1\,$ rad/s"##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: r##"OCR: the second theta(t0) is theta'(t0), by its unit rad/s"##,
        },
    },
    Sentence {
        section: "Fig. 7",
        place: "caption",
        printed: r##"Simulation plots for 35 s."##,
        assessment: Checked {
            checks: &["prose.fig7.setup"],
            note: "",
        },
    },
    Sentence {
        section: "Fig. 7",
        place: "caption",
        printed: r##"The second figure in second row shows a converging to zero."##,
        assessment: Checked {
            checks: &["prose.fig7.rho"],
            note: r##"OCR: 'a' for rho"##,
        },
    },
    Sentence {
        section: "VI-C",
        place: "after (87)",
        printed: r##"Similarly, as all of the speeds approach 0 due to asymptotic stability, $\phi_3$ also approaches 0 asymptotically."##,
        assessment: Checked {
            checks: &["prose.phi3"],
            note: "",
        },
    },
    Sentence {
        section: "VI-D",
        place: "after (87)",
        printed: r##"The higher level controller is conditionally executed only when $|\alpha| \leq \epsilon$ , where $\epsilon \ll 1$ ."##,
        assessment: Checked {
            checks: &["prose.gating_rate"],
            note: "",
        },
    },
    Sentence {
        section: "VI-D",
        place: "after (87)",
        printed: r##"This ensures that the lower level controller has sufficiently converged."##,
        assessment: NotCheckable {
            reason: Reason::Intention,
            why: r##"why the higher level is gated"##,
        },
    },
    Sentence {
        section: "VI-D",
        place: "after (87)",
        printed: r##"Most simulation parameters are the same as in Table I."##,
        assessment: Checked {
            checks: &["prose.table_i"],
            note: "",
        },
    },
    Sentence {
        section: "VI-D",
        place: "after (87)",
        printed: r##"Modified and additional parameters are given in Table II."##,
        assessment: Checked {
            checks: &["prose.table_ii"],
            note: "",
        },
    },
    Sentence {
        section: "VI-D",
        place: "after (87)",
        printed: r##"Fig. 7 show the controllers at work."##,
        assessment: NotCheckable {
            reason: Reason::Layout,
            why: r##"points to the figure"##,
        },
    },
    Sentence {
        section: "VI-D",
        place: "after (87)",
        printed: r##"They take the vehicle from an offset of $\rho(0) = 2.5$ and, with some arbitrarily given initial orientation, heading, and turning speeds, to the origin at rest."##,
        assessment: Checked {
            checks: &["prose.fig7.at_rest"],
            note: "",
        },
    },
    Sentence {
        section: "VI-D",
        place: "after (87)",
        printed: r##"During this motion, the vehicle pitch motion is restricted to $\pm 5^{\circ}$ ."##,
        assessment: Checked {
            checks: &["prose.fig7.pitch"],
            note: "",
        },
    },
    Sentence {
        section: "Appendix",
        place: "after (87)",
        printed: r##"Detailed expressions from Section II are shown as follows, with (87) and (88) shown at the top of the page."##,
        assessment: NotCheckable {
            reason: Reason::Layout,
            why: r##"about the page layout"##,
        },
    },
];
