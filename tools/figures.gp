# Draws the analogues of the paper's Figures 3 and 4 from the panel files
# tools/figures.sh writes. Variables (set with -e): dir, term, ext, noise,
# budget, horizon, trials, the blind baselines b0/b0lo/b0hi (deterministic)
# and b1/b1lo/b1hi (stochastic), axis ranges x3max, v3max, x4min, x4max,
# v4max.
if (term eq 'svg') {
  set terminal svg size 1000,760 dynamic font 'sans,12' background '#ffffff'
} else {
  set terminal term size 1000,760 font 'sans,10'
}
set datafile missing 'NaN'
# The key sits in headroom above 1, clear of the curves; not opaque, so
# the right-hand axis labels behind it stay readable.
set key top center horizontal font ',9' samplen 2.5 width -1 noopaque
set grid ytics lc '#dddddd'
set yrange [0:1.22]
set ytics 0,0.2,1 nomirror tc '#1f4fbf'
set y2tics nomirror tc '#c0392b'
set ylabel 'success rate' tc '#1f4fbf'
set y2label 'velocity error (m/s)' tc '#c0392b'
set bars 1.0
blue = '#1f4fbf'; red = '#c0392b'; grey = '#777777'

# The blind walker's 95 % band is shaded behind each panel.
set style fill transparent solid 0.15 noborder

set output dir.'/fig3.'.ext
set multiplot layout 2,2 title sprintf('Success rate and velocity error against planning horizon (budget %s simulated s per cycle, %s trials per point, 95%% intervals)', budget, trials) font ',11'
set xlabel 'planning horizon (s)'
set xrange [0:x3max]
set y2range [0:v3max]
do for [row in 'det sto'] {
  do for [p in 'uct mcds'] {
    f = dir.'/fig3_'.p.'_'.row.'.dat'
    bl = (row eq 'det') ? b0 : b1
    bllo = (row eq 'det') ? b0lo : b1lo
    blhi = (row eq 'det') ? b0hi : b1hi
    set title sprintf('%s, %s', ((p eq 'uct') ? 'UCT' : 'MCDS'), (row eq 'det') ? 'deterministic world' : sprintf('stochastic world (noise %s)', noise))
    plot '+' using 1:(bllo):(blhi) with filledcurves lc rgb grey notitle, \
         bl with lines lc rgb grey dt 3 lw 1.5 title 'blind walker', \
         f using 1:2 with lines lc rgb blue lw 2 title 'success rate', \
         f using 1:2:3:4 with yerrorbars lc rgb blue pt 7 ps 0.6 notitle, \
         f using 1:5 axes x1y2 with lines lc rgb red dt 2 lw 2 title 'velocity error', \
         f using 1:5:6:7 axes x1y2 with yerrorbars lc rgb red pt 5 ps 0.5 notitle
  }
}
unset multiplot

if (term eq 'svg') {
  set terminal svg size 1000,420 dynamic font 'sans,12' background '#ffffff'
} else {
  set terminal term size 1000,420 font 'sans,10'
}
set output dir.'/fig4.'.ext
set multiplot layout 1,2 title sprintf('Success rate and velocity error against simulated planning time per cycle (horizon %s s, deterministic world, %s trials per point)', horizon, trials) font ',11'
set xlabel 'simulated seconds per 0.3 s decision cycle'
set logscale x
set xrange [x4min:x4max]
set xtics (3, 6, 10, 15, 30, 60, 100)
set y2range [0:v4max]
do for [p in 'uct mcds'] {
  f = dir.'/fig4_'.p.'.dat'
  set title ((p eq 'uct') ? 'UCT' : 'MCDS')
  plot '+' using 1:(b0lo):(b0hi) with filledcurves lc rgb grey notitle, \
       b0 with lines lc rgb grey dt 3 lw 1.5 title 'blind walker', \
       f using 1:2 with lines lc rgb blue lw 2 title 'success rate', \
       f using 1:2:3:4 with yerrorbars lc rgb blue pt 7 ps 0.6 notitle, \
       f using 1:5 axes x1y2 with lines lc rgb red dt 2 lw 2 title 'velocity error', \
       f using 1:5:6:7 axes x1y2 with yerrorbars lc rgb red pt 5 ps 0.5 notitle
}
unset multiplot
