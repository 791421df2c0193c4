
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
