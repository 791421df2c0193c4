# A weighted playbook of the cmd02 plays (weight<TAB>play file base name).
1	naive_offense
2	two_attackers_corner_pass
1.5	defend_the_goal
1	loose_ball_midfield
1	our_kickoff
1	their_kickoff
1	our_freekick
1	their_freekick
1	our_penalty
1	their_penalty
0.5	spin_out_of_corner
1	crowded_defense
1	press_in_their_half
