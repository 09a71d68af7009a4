# docs/validation.md, "Brief section 8": every qualitative trend of brief section 8 that a
# 3D cut can show, as small replicated studies (quick profile, seeds 1-3), one database.
#   rockcut run studies/validation-section8-3d.yaml
#   rockcut summary results/validation-section8-3d.db --x back_rake_deg --by confinement_mpa
study: validation-section8-3d
kind: suite
studies: [validation-section8/back-rake.yaml, validation-section8/side-rake.yaml,
          validation-section8/cutter-geometry.yaml, validation-section8/grooves.yaml]
