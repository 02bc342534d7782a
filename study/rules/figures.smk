# One rule per figure of the paper; each declares the data and the script (and the shared helpers) it reads.
FIG = f"{OUT}/figures"
FIG_COMMON = "figures/common.py"


rule fig1_periodic:
    input:
        runs=case_info("periodic")["runs"],
        common=FIG_COMMON,
    output:
        pdf=f"{FIG}/fig1_periodic.pdf",
        png=f"{FIG}/fig1_periodic.png",
    log:
        f"{OUT}/logs/figures/fig1_periodic.log",
    script:
        "../../figures/fig1_periodic.py"


rule fig2_bottom_diameter:
    input:
        data=inputs_of(diameter_series() + [deep_case()], "runs", "fit"),
        common=FIG_COMMON,
    output:
        pdf=f"{FIG}/fig2_bottom_diameter.pdf",
        png=f"{FIG}/fig2_bottom_diameter.png",
    log:
        f"{OUT}/logs/figures/fig2_bottom_diameter.log",
    params:
        cases=diameter_series() + [deep_case()],
    script:
        "../../figures/fig_bottom_series.py"


rule fig3_bottom_vs_internal:
    input:
        data=inputs_of(diameter_series(), "runs"),
        common=FIG_COMMON,
    output:
        pdf=f"{FIG}/fig3_bottom_vs_internal.pdf",
        png=f"{FIG}/fig3_bottom_vs_internal.png",
    log:
        f"{OUT}/logs/figures/fig3_bottom_vs_internal.log",
    params:
        cases=diameter_series(),
    script:
        "../../figures/fig3_bottom_vs_internal.py"


rule fig4_bottom_friction:
    input:
        data=inputs_of(friction_series(), "runs", "fit"),
        common=FIG_COMMON,
    output:
        pdf=f"{FIG}/fig4_bottom_friction.pdf",
        png=f"{FIG}/fig4_bottom_friction.png",
    log:
        f"{OUT}/logs/figures/fig4_bottom_friction.log",
    params:
        cases=friction_series(),
    script:
        "../../figures/fig_bottom_series.py"


rule fig5_saturation:
    input:
        study=f"{OUT}/study/study.json",
        common=FIG_COMMON,
    output:
        pdf=f"{FIG}/fig5_saturation.pdf",
        png=f"{FIG}/fig5_saturation.png",
    log:
        f"{OUT}/logs/figures/fig5_saturation.log",
    params:
        diameter_series=diameter_series(),
        friction_series=friction_series(),
        particle_diameter_m=D_PARTICLE,
    script:
        "../../figures/fig5_saturation.py"


rule fig6_stress_ratio:
    input:
        data=inputs_of(diameter_series() + friction_series(), "runs", "profiles", "fit"),
        common=FIG_COMMON,
    output:
        pdf=f"{FIG}/fig6_stress_ratio.pdf",
        png=f"{FIG}/fig6_stress_ratio.png",
    log:
        f"{OUT}/logs/figures/fig6_stress_ratio.log",
    params:
        diameter_series=diameter_series(),
        friction_series=friction_series(),
    script:
        "../../figures/fig6_stress_ratio.py"


rule fig7_contacts:
    input:
        runs=base_case()["runs"],
        profiles=base_case()["profiles"],
        common=FIG_COMMON,
    output:
        pdf=f"{FIG}/fig7_contacts.pdf",
        png=f"{FIG}/fig7_contacts.png",
    log:
        f"{OUT}/logs/figures/fig7_contacts.log",
    script:
        "../../figures/fig7_contacts.py"


rule fig8_packing:
    input:
        runs=[base_case()["runs"][0]] + ([contrast_case()["runs"][0]] if contrast_case() else []),
        common=FIG_COMMON,
    output:
        pdf=f"{FIG}/fig8_packing.pdf",
        png=f"{FIG}/fig8_packing.png",
    log:
        f"{OUT}/logs/figures/fig8_packing.log",
    params:
        labels=[packing_label(base_case(), "base case")]
        + ([packing_label(contrast_case(), contrast_role() + " container")] if contrast_case() else []),
    script:
        "../../figures/fig8_packing.py"


# The speed-accuracy trade (study/rules/trade.smk): cost against error per output.
rule fig_trade:
    input:
        trade=f"{TRADE}/trade.json",
        common=FIG_COMMON,
    output:
        pdf=f"{FIG}/fig_trade.pdf",
        png=f"{FIG}/fig_trade.png",
    log:
        f"{OUT}/logs/figures/fig_trade.log",
    script:
        "../../figures/fig_trade.py"


# The analyses of docs/fit.md ("Analyses"): apparent mass with the screening-mass fit, wall mobilisation.
rule fig_apparent_mass:
    input:
        fits=inputs_of(diameter_series() + friction_series(), "fit"),
        common=FIG_COMMON,
    output:
        pdf=f"{FIG}/fig_apparent_mass.pdf",
        png=f"{FIG}/fig_apparent_mass.png",
    log:
        f"{OUT}/logs/figures/fig_apparent_mass.log",
    params:
        diameter_series=diameter_series(),
        friction_series=friction_series(),
    script:
        "../../figures/fig_apparent_mass.py"


rule fig_mobilisation:
    input:
        fits=inputs_of(diameter_series() + friction_series(), "fit"),
        common=FIG_COMMON,
    output:
        pdf=f"{FIG}/fig_mobilisation.pdf",
        png=f"{FIG}/fig_mobilisation.png",
    log:
        f"{OUT}/logs/figures/fig_mobilisation.log",
    params:
        diameter_series=diameter_series(),
        friction_series=friction_series(),
        particle_diameter_m=D_PARTICLE,
    script:
        "../../figures/fig_mobilisation.py"


FIGURES = ["fig1_periodic", "fig2_bottom_diameter", "fig3_bottom_vs_internal", "fig4_bottom_friction",
           "fig5_saturation", "fig6_stress_ratio", "fig7_contacts", "fig8_packing", "fig_trade",
           "fig_apparent_mass", "fig_mobilisation"]
