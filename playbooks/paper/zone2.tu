# The paper's second play of Sect. 5 (not printed in the paper): the same attack
# as Table 2's AttackWithThree, selected when our ball is in zone 2 (around the
# centre line) and at least 4 of our robots are active. The AttackerMain goes for
# the ball, the AttackerAssists position in their zones beside the penalty area,
# the Defender stays just behind the centre circle.
AttackFromZone2

PRECOND ourBall && ballZone2 && 4
INVARIANTS ourBall
role[0]
  Goalkeeper
  GOAL
role[1]
  AttackerMain
  BALL_POS
role[2]
  AttackerAssist
  PENALTYAREA_CORNER_LEFT
  ZONE_A
role[3]
  AttackerAssist
  PENALTYAREA_CORNER_RIGHT
  ZONE_B
role[4]
  Defender
  {0, -CIRCLERADIUS}
