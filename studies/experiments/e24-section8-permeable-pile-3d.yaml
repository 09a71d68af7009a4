# docs/cutting-experiments.md, E24: brief section 8's geometry trends (the suite of
# studies/validation-section8-3d.yaml) on E21's lamp and friction: the pile wholly above
# the initial surface lets the mud through (confinement_loads: permeable-pile), cutter
# friction 0.235 (studies/experiments/cards/vosges-3d-permeable-pile.yaml); three seeds.
study: e24-section8-permeable-pile-3d
kind: suite
studies: [e24-section8/back-rake.yaml, e24-section8/side-rake.yaml,
          e24-section8/cutter-geometry.yaml, e24-section8/grooves.yaml]
