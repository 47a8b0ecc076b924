package mcplan.spy;

import java.awt.Dimension;
import java.awt.Window;
import java.awt.event.ActionEvent;
import java.beans.PropertyVetoException;
import javax.swing.AbstractAction;
import javax.swing.Action;
import javax.swing.JDesktopPane;
import javax.swing.JInternalFrame;
import javax.swing.SwingUtilities;
import javax.swing.event.InternalFrameAdapter;
import javax.swing.event.InternalFrameEvent;

import lcm.spy.ChannelData;
import lcm.spy.SpyPlugin;
import mcplan.planner_plan_t;

/**
 * lcm-spy plugin: right-click a channel carrying mcplan.planner_plan_t
 * (MCPLAN_PLAN) and choose "mcplan plan view" to watch the ground, the
 * robot's path so far, the robot now and the planner's predicted path,
 * live. lcm-spy finds this class on its class path (make spy puts
 * build/gen/mcplan-spy.jar there) because it implements SpyPlugin and has
 * a public no-argument constructor.
 */
public class PlanPlugin implements SpyPlugin {
  public static final String NAME = "mcplan plan view";

  public PlanPlugin() {}

  @Override
  public boolean canHandle(long fingerprint) {
    return fingerprint == planner_plan_t.LCM_FINGERPRINT;
  }

  @Override
  public Action getAction(JDesktopPane desktop, ChannelData cd) {
    return new OpenAction(desktop, cd);
  }

  /** Opens one view in the desktop lcm-spy gives the plugin. */
  static final class OpenAction extends AbstractAction {
    private static final long serialVersionUID = 1L;
    private final JDesktopPane desktop;
    private final ChannelData cd;

    OpenAction(JDesktopPane desktop, ChannelData cd) {
      super(PlanPlugin.NAME); // not Action.NAME, which a bare NAME means here
      this.desktop = desktop;
      this.cd = cd;
    }

    @Override
    public void actionPerformed(ActionEvent e) {
      final PlanView view;
      try {
        view = PlanView.open(cd.name);
      } catch (java.io.IOException ex) {
        System.err.println("mcplan plan view: cannot open LCM: " + ex.getMessage());
        return;
      }
      JInternalFrame f = new JInternalFrame(PlanPlugin.NAME + ": " + cd.name, true, true, true, true);
      f.setContentPane(view);
      f.addInternalFrameListener(new InternalFrameAdapter() {
        @Override
        public void internalFrameClosed(InternalFrameEvent ev) {
          view.close();
        }
      });
      // lcm-spy's window for a plugin is 500 x 400: room for the picture.
      Window w = SwingUtilities.getWindowAncestor(desktop);
      if (w != null && (w.getWidth() < 960 || w.getHeight() < 520))
        w.setSize(new Dimension(Math.max(w.getWidth(), 960), Math.max(w.getHeight(), 520)));
      f.setSize(900, 440);
      desktop.add(f);
      f.setVisible(true);
      try {
        f.setMaximum(true);
      } catch (PropertyVetoException ignored) {
        // A desktop that refuses keeps the frame at its own size.
      }
    }
  }
}
