# The "Beyond the paper" figure: success rate and velocity error against
# the simulated budget per cycle for MCDS's generators, each without
# (solid) and with --reuse (dashed). Made by tools/beyond.sh (variables
# dir, term, ext, trials).
if (term eq 'svg') {
  set terminal svg size 1000,420 dynamic font 'sans,12' background '#ffffff'
} else {
  set terminal term size 1000,420 font 'sans,10'
}
set datafile missing 'NaN'
set output dir.'/beyond.'.ext
set multiplot layout 1,2 title sprintf('MCDS discrepancy generators and reuse, gap terrain, horizon 3 s, deterministic (up to %s trials a point, 95%% intervals)', trials) font ',11'
set xlabel 'simulated seconds per 0.3 s decision cycle'
set logscale x
set xrange [2.5:75]
set xtics (3, 6, 10, 15, 30, 60)
set grid ytics lc '#dddddd'
set key bottom right font ',9' samplen 2.5
set bars 1.0
c1 = '#1f4fbf'; c2 = '#c0392b'; c3 = '#27884a'
names = 'mcds mcds_hazard mcds_learned'
titles = 'uniform hazard learned'
cols = c1.' '.c2.' '.c3
set title 'success rate'
set yrange [0:1.05]
plot for [i=1:3] dir.'/beyond_'.word(names,i).'.dat' using ($1*(0.97+0.03*i)):2:3:4 with yerrorlines lc rgb word(cols,i) lw 2 pt 7 ps 0.6 title word(titles,i), \
     for [i=1:3] dir.'/beyond_'.word(names,i).'_reuse.dat' using ($1*(0.97+0.03*i)):2:3:4 with yerrorlines lc rgb word(cols,i) dt 2 lw 2 pt 5 ps 0.6 title word(titles,i).' + reuse'
set title 'velocity error of the walks that succeeded (m/s)'
set yrange [0:0.6]
set key top right
plot for [i=1:3] dir.'/beyond_'.word(names,i).'.dat' using ($1*(0.97+0.03*i)):5:6:7 with yerrorlines lc rgb word(cols,i) lw 2 pt 7 ps 0.6 title word(titles,i), \
     for [i=1:3] dir.'/beyond_'.word(names,i).'_reuse.dat' using ($1*(0.97+0.03*i)):5:6:7 with yerrorlines lc rgb word(cols,i) dt 2 lw 2 pt 5 ps 0.6 title word(titles,i).' + reuse'
unset multiplot
