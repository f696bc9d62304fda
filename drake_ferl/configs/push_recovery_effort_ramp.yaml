# The servo-effort walker of push_recovery_effort_cost10_100N.yaml (655,360 steps at pushes of
# 10-100 N, servos saturated 0.35 % of the time walking alone, analysis/pushes/recovery_effort/)
# trained on with the push ceiling rising again, slowly: by 10 N after each update in which
# 85 % of the 5 s training episodes lasted (that run held 86-94 % at 100 N). With the
# curriculum's 25 N at 50 %, the ceiling rose to 150 N within 61 k steps and the saturation
# with it (push_recovery_effort_cost10.yaml, the base here; cost10_100N differs from it only in
# its pushes).
base: push_recovery_effort_cost10.yaml
init_from: analysis/pushes/recovery_effort/cost10_100N/best
push_curriculum: {step: 10.0, promote_at: 0.85}
timesteps: 1000000
