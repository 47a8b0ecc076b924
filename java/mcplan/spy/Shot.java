package mcplan.spy;

import java.awt.Color;
import java.awt.Component;
import java.awt.Container;
import java.awt.Point;
import java.awt.Rectangle;
import java.awt.Robot;
import java.awt.Window;
import java.awt.geom.Point2D;
import java.awt.image.BufferedImage;
import java.io.File;
import java.io.IOException;
import java.lang.reflect.Constructor;
import java.lang.reflect.Field;
import java.util.ArrayList;
import java.util.List;
import java.util.Map;
import java.util.concurrent.atomic.AtomicReference;
import javax.imageio.ImageIO;
import javax.swing.Action;
import javax.swing.SwingUtilities;

import lcm.lcm.LCM;
import lcm.lcm.LCMDataInputStream;
import lcm.lcm.LCMSubscriber;
import lcm.spy.ChannelData;
import lcm.spy.Spy;
import lcm.spy.SpyPlugin;
import mcplan.planner_plan_t;
import mcplan.robot_state_t;
import mcplan.terrain_t;

/**
 * The headless check behind `make spy-shot` (tools/spy-shot.sh runs it
 * under xvfb next to a lockstep run). It starts lcm-spy itself (lcm.spy.Spy,
 * which discovers the plugin on the class path), waits until lcm-spy has
 * seen the plan channel, opens the plugin the way lcm-spy's right-click
 * menu does (lcm-spy's own PluginStarter action), waits for the run to end
 * (a file appears), takes a screenshot of the plugin's window with
 * java.awt.Robot, and checks its pixels against the messages it decoded
 * itself: the ground under the robot, the robot, and the plan's segments in
 * their actions' colours where the last plan message puts them.
 *
 *   Shot OUT.png DONE_FILE [TIMEOUT_S]     exit 0: every check passed
 */
public final class Shot {
  static int failures;

  static void check(String what, boolean ok) {
    System.out.println("  " + (ok ? "ok" : "FAILED") + ": " + what);
    if (!ok) failures++;
  }

  /** The newest messages, decoded here, independently of the plugin. */
  static final class Own implements LCMSubscriber {
    final AtomicReference<planner_plan_t> plan = new AtomicReference<>();
    final AtomicReference<terrain_t> terrain = new AtomicReference<>();
    final AtomicReference<robot_state_t> state = new AtomicReference<>();
    volatile long plans;

    @Override
    public void messageReceived(LCM l, String ch, LCMDataInputStream ins) {
      try {
        if (ch.equals("MCPLAN_PLAN")) {
          plan.set(new planner_plan_t(ins));
          plans++;
        } else if (ch.equals("MCPLAN_TERRAIN")) terrain.set(new terrain_t(ins));
        else if (ch.equals("MCPLAN_STATE")) state.set(new robot_state_t(ins));
      } catch (IOException e) {
        System.out.println("  shot: undecodable message on " + ch);
      }
    }
  }

  /** Publishes malformed messages on the plan, state and terrain channels:
   * another type, random bytes, a truncated plan, and plans whose path
   * length, numbers or action indices are wrong. Returns how many. */
  static int sendBad(LCM lcm, planner_plan_t good) throws IOException {
    java.util.Random rnd = new java.util.Random(7);
    List<byte[]> msgs = new ArrayList<>();
    List<String> chans = new ArrayList<>();
    byte[] junk = new byte[300];
    rnd.nextBytes(junk);
    msgs.add(junk);
    chans.add("MCPLAN_PLAN");
    msgs.add(junk);
    chans.add("MCPLAN_STATE");
    msgs.add(junk);
    chans.add("MCPLAN_TERRAIN");
    if (good != null) {
      lcm.lcm.LCMDataOutputStream o = new lcm.lcm.LCMDataOutputStream();
      good.encode(o);
      byte[] enc = o.toByteArray();
      msgs.add(java.util.Arrays.copyOf(enc, enc.length / 2)); // truncated
      chans.add("MCPLAN_PLAN");
      msgs.add(enc); // a plan on the state channel: another type
      chans.add("MCPLAN_STATE");
      for (int k = 0; k < 4; k++) {
        planner_plan_t p = good.copy();
        if (k == 0) p.n_points = (short) (p.plan_len + 2);
        if (k == 1 && p.n_points > 0) p.px[0] = Double.NaN;
        if (k == 1 && p.n_points == 0) p.x = Double.NaN;
        if (k == 2 && p.plan_len > 0) p.plan[0] = (short) p.n_actions;
        if (k == 2 && p.plan_len == 0) p.executing = (short) p.n_actions;
        if (k == 3) p.falls = p.rollouts + 1;
        lcm.lcm.LCMDataOutputStream q = new lcm.lcm.LCMDataOutputStream();
        p.encode(q);
        msgs.add(q.toByteArray());
        chans.add("MCPLAN_PLAN");
      }
    }
    for (int i = 0; i < msgs.size(); i++) {
      byte[] b = msgs.get(i);
      lcm.publish(chans.get(i), b, 0, b.length);
    }
    return msgs.size();
  }

  static <T> T field(Object o, String name, Class<T> type) throws ReflectiveOperationException {
    Field f = o.getClass().getDeclaredField(name);
    f.setAccessible(true);
    return type.cast(f.get(o));
  }

  static double[] field(Object o, String name) {
    try {
      Object v = o.getClass().getField(name).get(o);
      return v instanceof double[] ? (double[]) v : null;
    } catch (ReflectiveOperationException e) {
      return null;
    }
  }

  static PlanView findView(Component c) {
    if (c instanceof PlanView) return (PlanView) c;
    if (c instanceof Container)
      for (Component k : ((Container) c).getComponents()) {
        PlanView v = findView(k);
        if (v != null) return v;
      }
    return null;
  }

  static boolean near(int rgb, Color c, int tol) {
    int r = (rgb >> 16) & 0xff, g = (rgb >> 8) & 0xff, b = rgb & 0xff;
    return Math.abs(r - c.getRed()) <= tol && Math.abs(g - c.getGreen()) <= tol
        && Math.abs(b - c.getBlue()) <= tol;
  }

  /** Whether colour c is within r pixels of (x, y) in the image. */
  static boolean has(BufferedImage im, double x, double y, int r, Color c) {
    int cx = (int) Math.round(x), cy = (int) Math.round(y);
    for (int dy = -r; dy <= r; dy++)
      for (int dx = -r; dx <= r; dx++) {
        int px = cx + dx, py = cy + dy;
        if (px >= 0 && py >= 0 && px < im.getWidth() && py < im.getHeight()
            && near(im.getRGB(px, py), c, 2))
          return true;
      }
    return false;
  }

  public static void main(String[] args) throws Exception {
    if (args.length < 2) {
      System.err.println("usage: Shot OUT.png DONE_FILE [TIMEOUT_S]");
      System.exit(2);
    }
    File out = new File(args[0]), done = new File(args[1]);
    double timeout = args.length > 2 ? Double.parseDouble(args[2]) : 90;
    long t0 = System.nanoTime();

    Own own = new Own();
    LCM mine = new LCM();
    mine.subscribe("MCPLAN_PLAN", own);
    mine.subscribe("MCPLAN_TERRAIN", own);
    mine.subscribe("MCPLAN_STATE", own);

    Spy spy = new Spy(null);
    @SuppressWarnings("unchecked")
    List<SpyPlugin> plugins = (List<SpyPlugin>) field(spy, "plugins", List.class);
    SpyPlugin ours = null;
    for (SpyPlugin p : plugins)
      if (p instanceof PlanPlugin) ours = p;
    check("lcm-spy found the plan plugin on its class path", ours != null);
    if (ours == null) System.exit(1);

    // Wait until lcm-spy itself has heard the plan channel and knows its type.
    @SuppressWarnings("unchecked")
    Map<String, ChannelData> channels = (Map<String, ChannelData>) field(spy, "channelMap", Map.class);
    ChannelData cd = null;
    while ((System.nanoTime() - t0) * 1e-9 < timeout) {
      synchronized (channels) {
        cd = channels.get("MCPLAN_PLAN");
      }
      if (cd != null && cd.cls != null) break;
      Thread.sleep(50);
    }
    check("lcm-spy hears MCPLAN_PLAN and decodes it as mcplan.planner_plan_t",
        cd != null && cd.cls == planner_plan_t.class);
    if (cd == null || cd.cls == null) System.exit(1);
    check("the plugin offers itself for that channel (canHandle)", ours.canHandle(cd.fingerprint));

    // What the channel's right-click menu item does.
    Class<?> starter = Class.forName("lcm.spy.Spy$PluginStarter");
    Constructor<?> mk = starter.getDeclaredConstructor(Spy.class, SpyPlugin.class, ChannelData.class);
    mk.setAccessible(true);
    Object st = mk.newInstance(spy, ours, cd);
    java.lang.reflect.Method getAction = starter.getDeclaredMethod("getAction");
    getAction.setAccessible(true);
    Action open = (Action) getAction.invoke(st);
    check("the menu item is called \"" + PlanPlugin.NAME + "\"",
        PlanPlugin.NAME.equals(open.getValue(Action.NAME)));
    SwingUtilities.invokeAndWait(() -> open.actionPerformed(null));

    PlanView view = null;
    Window win = null;
    for (Window w : Window.getWindows()) {
      PlanView v = findView(w);
      if (v != null) {
        view = v;
        win = w;
      }
    }
    if (view == null) {
      check("the plugin opened its view", false);
      System.exit(1);
    }
    // Bad messages on the view's channels, each of which it must count and
    // not draw; sent before the run the picture shows.
    int bad = sendBad(mine, own.plan.get());
    for (int i = 0; i < 100 && view.snapshot().rejected < bad; i++) Thread.sleep(20);
    check("the plugin opened its view", true);
    System.out.flush();

    while (!done.exists() && (System.nanoTime() - t0) * 1e-9 < timeout) Thread.sleep(100);
    check("the run ended within " + timeout + " s", done.exists());
    Thread.sleep(700); // the last messages, and a repaint
    planner_plan_t plan = own.plan.get();
    terrain_t terrain = own.terrain.get();
    robot_state_t state = own.state.get();
    check("plan, terrain and state messages arrived", plan != null && terrain != null && state != null);
    if (plan == null || terrain == null || state == null) System.exit(1);
    final PlanView fv = view;
    SwingUtilities.invokeAndWait(() -> fv.paintImmediately(0, 0, fv.getWidth(), fv.getHeight()));
    PlanView.Frame frame = view.lastFrame();
    check("the view painted a frame", frame != null);
    if (frame == null) System.exit(1);
    PlanView.Snapshot snap = frame.snap;
    check("the frame shows the last plan (cycle " + plan.cycle + ")",
        snap.plan != null && snap.plan.cycle == plan.cycle && snap.plan.run_id == plan.run_id);
    check("the plugin rejected exactly the " + bad + " bad messages sent to it (" + snap.rejected + ")",
        snap.rejected == bad);
    System.out.printf("  plugin: %d plans, %d states, %d terrains decoded, %d frames painted;"
        + " this driver: %d plans; longest message %.2f ms; frames %.1f ms mean, %.1f ms longest%n",
        snap.plans, snap.states, snap.terrains, view.framesPainted(), own.plans,
        1e3 * view.maxHandleSeconds(), 1e3 * view.meanPaintSeconds(), 1e3 * view.maxPaintSeconds());
    // Reported, not checked: wall-clock times are no test on a shared machine.

    // The screenshot: what is on the (virtual) screen where the window is.
    Rectangle wb = win.getBounds();
    Point wo = win.getLocationOnScreen(), vo = view.getLocationOnScreen();
    BufferedImage im = new Robot().createScreenCapture(new Rectangle(wo.x, wo.y, wb.width, wb.height));
    ImageIO.write(im, "png", out);
    System.out.println("  wrote " + out + " (" + im.getWidth() + " x " + im.getHeight() + ")");
    double ox = vo.x - wo.x, oy = vo.y - wo.y;

    Ink ink = new Ink(plan, terrain, state, frame, ox, oy, view.getWidth(), view.getHeight());
    int drawn = ink.run(im, true);
    // The same checks on a picture with nothing drawn (the background
    // only) must fail, or they prove nothing.
    BufferedImage blank = new BufferedImage(im.getWidth(), im.getHeight(), BufferedImage.TYPE_INT_RGB);
    java.awt.Graphics2D bg = blank.createGraphics();
    bg.setColor(PlanView.SKY);
    bg.fillRect(0, 0, blank.getWidth(), blank.getHeight());
    bg.dispose();
    int failures0 = failures;
    int drawnBlank = ink.run(blank, false);
    failures = failures0;
    int want = ink.expected();
    check("the robot, ground and plan checks pass (" + drawn + " of " + want
        + "), and fail on an empty picture (" + drawnBlank + " pass there)",
        drawn == want && drawnBlank == 0);

    // lcm-spy (and its window) stay up until the process exits here.
    System.exit(failures == 0 ? 0 : 1);
  }

  /** The pixel checks: what the last messages say must be drawn where. */
  static final class Ink {
    final planner_plan_t plan;
    final terrain_t terrain;
    final robot_state_t state;
    final PlanView.Frame frame;
    final double ox, oy;
    final int vw, vh;
    BufferedImage im;
    boolean print;
    int inkPassed;

    Ink(planner_plan_t plan, terrain_t terrain, robot_state_t state, PlanView.Frame frame,
        double ox, double oy, int vw, int vh) {
      this.plan = plan;
      this.terrain = terrain;
      this.state = state;
      this.frame = frame;
      this.ox = ox;
      this.oy = oy;
      this.vw = vw;
      this.vh = vh;
    }

    /** A check of something drawn: counted, and reported when printing. */
    void ink(String what, boolean ok) {
      if (ok) inkPassed++;
      if (print) check(what, ok);
    }

    void inkCheck(String what, boolean ok) {
      if (print) check(what, ok);
    }

    /** Obstacles the terrain message carries (fields of issue 11's box
     * list, read as the plugin reads them), or 0. */
    int boxes() {
      try {
        Object n = terrain.getClass().getField("n_boxes").get(terrain);
        return n instanceof Number ? ((Number) n).intValue() : 0;
      } catch (ReflectiveOperationException e) {
        return 0;
      }
    }

    boolean top() {
      return !"biped2d".equals(PlanView.name(plan.domain, 0));
    }

    /** Ink checks that apply: the robot and the plan, and the ground (from
     * the side) or the obstacles (from above, when the message has some). */
    int expected() {
      return 2 + (!top() || boxes() > 0 ? 1 : 0);
    }

    /** Runs every check on `image`; returns how many of the ink checks
     * (robot, ground or obstacles, plan) passed. */
    int run(BufferedImage image, boolean report) {
      im = image;
      print = report;
      inkPassed = 0;
      boolean top = top();
      // The view draws the robot where the plan starts (the state planned from).
      double rh = plan.x, rv = top ? plan.y : plan.z;
      Point2D r = frame.toPixel(rh, rv);
      // Its body, and its legs half way to each foot (from above: the feet).
      boolean body = has(im, ox + r.getX(), oy + r.getY(), 2, PlanView.ROBOT);
      int legs = 0;
      for (int l = 0; l < 2; l++) {
        Point2D ft = frame.toPixel(plan.foot_x[l], top ? plan.foot_y[l] : plan.foot_z[l]);
        double lx = top ? ft.getX() : 0.5 * (r.getX() + ft.getX());
        double ly = top ? ft.getY() : 0.5 * (r.getY() + ft.getY());
        if (has(im, ox + lx, oy + ly, 1, PlanView.ROBOT)) legs++;
      }
      ink(String.format("the robot is drawn at x %.2f m (pixel %.0f, %.0f), body and %s (%d of 2)",
          rh, r.getX(), r.getY(), top ? "feet" : "legs", legs), body && legs == 2);

      if (!top) {
        // The platform under the robot, or the nearest one (the body may be
        // over a gap, between two steps).
        int under = -1, gaps = 0, gapsSeen = 0;
        double best = 1e9;
        for (int i = 0; i < terrain.n_platforms; i++) {
          double d = rh < terrain.x0[i] ? terrain.x0[i] - rh : rh > terrain.x1[i] ? rh - terrain.x1[i] : 0;
          if (d < best) {
            best = d;
            under = i;
          }
        }
        inkCheck("a platform lies within 1 m of the robot in the terrain message", under >= 0 && best < 1);
        if (under >= 0) {
          double gx = Math.max(terrain.x0[under] + 0.02, Math.min(terrain.x1[under] - 0.02, rh));
          Point2D g = frame.toPixel(gx, terrain.z[under] - 0.15);
          ink(String.format("the ground is drawn there (x %.2f m, 15 cm below its top at z %.2f m)",
              gx, terrain.z[under]), has(im, ox + g.getX(), oy + g.getY(), 0, PlanView.GROUND));
        }
        // Gaps in view: no ground drawn below the surface level between platforms.
        for (int i = 0; i + 1 < terrain.n_platforms; i++) {
          double a = terrain.x1[i], b = terrain.x0[i + 1];
          if (b - a < 0.1) continue;
          double zl = Math.min(terrain.z[i], terrain.z[i + 1]);
          Point2D g = frame.toPixel(0.5 * (a + b), zl - 0.15);
          if (g.getX() < 20 || g.getX() > vw - 20 || g.getY() > vh - 30)
            continue;
          gapsSeen++;
          if (has(im, ox + g.getX(), oy + g.getY(), 0, PlanView.SKY)) gaps++;
        }
        if (gapsSeen > 0)
          inkCheck("every gap in view is drawn as a gap (" + gaps + " of " + gapsSeen + ")", gaps == gapsSeen);
      }

      if (top()) {
        int nb = boxes();
        if (nb == 0) {
          inkCheck("no obstacles in this terrain message (it has no box list): none checked", true);
        } else {
          double[] bx = field(terrain, "box_x"), by = field(terrain, "box_y");
          int seenB = 0, drawnB = 0;
          for (int i = 0; bx != null && by != null && i < nb && i < bx.length; i++) {
            Point2D c = frame.toPixel(bx[i], by[i]);
            if (c.getX() < 10 || c.getY() < 10 || c.getX() > vw - 10 || c.getY() > vh - 10) continue;
            seenB++;
            if (has(im, ox + c.getX(), oy + c.getY(), 0, PlanView.BOX)) drawnB++;
          }
          ink("every obstacle in view is drawn (" + drawnB + " of " + seenB + ")",
              seenB > 0 && drawnB == seenB);
        }
      }

      // The plan: each segment's midpoint in its action's colour.
      int seen = 0, drawn = 0;
      double[] prev = top ? new double[] {plan.x, plan.y} : new double[] {plan.x, plan.z};
      for (int k = 0; k < plan.n_points; k++) {
        double[] q = PlanView.point(plan, top, k);
        int a = k == 0 ? plan.executing : plan.plan[k - 1];
        Point2D u = frame.toPixel(prev[0], prev[1]), v = frame.toPixel(q[0], q[1]);
        prev = q;
        double mx = 0.5 * (u.getX() + v.getX()), my = 0.5 * (u.getY() + v.getY());
        if (u.distance(v) < 12 || Math.hypot(mx - r.getX(), my - r.getY()) < 14 || mx < 0
            || my < 0 || mx >= vw || my >= vh)
          continue;
        seen++;
        if (has(im, ox + mx, oy + my, 1, PlanView.actionColor(a))) drawn++;
      }
      inkCheck("the plan has segments in view (" + seen + " of " + plan.n_points + ")", seen >= 3);
      ink("each is drawn in its action's colour (" + drawn + " of " + seen + ")",
          seen > 0 && drawn == seen);
      return inkPassed;
    }
  }
}
