
PRECOND their_side && !opp_our_side && offense
INVARIANT their_side && !defense
NUMROBOTS 1 6

ROLE 0
  Goalkeeper
ROLE 1
  AttackerMain
ROLE 2
  Defender
ROLE 3
  AttackerAssist front_center
ROLE 4
  AttackerAssist front_left
ROLE 5
  AttackerAssist front_right

