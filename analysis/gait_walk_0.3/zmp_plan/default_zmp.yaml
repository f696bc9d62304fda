# the default gait with the ZMP trunk plan (issue 18)
trunk_plan: zmp
