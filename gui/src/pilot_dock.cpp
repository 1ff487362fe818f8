#include "pilot_dock.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include "gamepad_input.h"
#include "pilot_controller.h"
#include "station_controller.h"

namespace tankside::gui {

namespace {

QString signedValue(double v) { return QString::asprintf("%+.2f", v); }

QString setPointText(double surge, double sway, double yaw) {
  return QStringLiteral("surge %1  sway %2  yaw %3").arg(signedValue(surge), signedValue(sway), signedValue(yaw));
}

QLabel* wrapped(QWidget* parent, const char* name) {
  auto* l = new QLabel(parent);
  l->setObjectName(name);
  l->setWordWrap(true);
  l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return l;
}

}  // namespace

PilotDock::PilotDock(PilotController& pilot, StationController& station, QWidget* parent)
    : QWidget(parent), pilot_(pilot), station_(station) {
  auto* layout = new QVBoxLayout(this);
  role_ = wrapped(this, "pilot_role");
  auto* buttons = new QHBoxLayout;
  take_ = new QPushButton(tr("Take pilot role"), this);
  take_->setObjectName("pilot_take");
  release_ = new QPushButton(tr("Release"), this);
  release_->setObjectName("pilot_release");
  buttons->addWidget(take_);
  buttons->addWidget(release_);
  answer_ = wrapped(this, "pilot_answer");
  enable_ = wrapped(this, "pilot_enable");
  command_ = wrapped(this, "pilot_command");
  command_->setStyleSheet("font-family: monospace; font-size: 11pt;");
  ack_ = wrapped(this, "pilot_ack");
  vehicle_ = wrapped(this, "pilot_vehicle");
  gamepad_ = wrapped(this, "pilot_gamepad");
  stop_ = new QPushButton(tr("STOP (Esc)"), this);
  stop_->setObjectName("pilot_stop");
  stop_->setStyleSheet("background: #a01818; color: white; font-weight: bold; padding: 4px;");
  stop_->setMinimumHeight(32);
  stop_->setFocusPolicy(Qt::NoFocus);
  take_->setFocusPolicy(Qt::NoFocus);
  release_->setFocusPolicy(Qt::NoFocus);
  auto* keys = new QLabel(tr("Drive: hold Space (pad: R1 or L1)\nW/S surge, A/D sway, Q/E yaw; Esc (pad: B) stops"),
                          this);
  keys->setStyleSheet("color: #909090;");
  keys->setWordWrap(true);
  layout->addWidget(role_);
  layout->addLayout(buttons);
  layout->addWidget(answer_);
  layout->addWidget(enable_);
  layout->addWidget(command_);
  layout->addWidget(ack_);
  layout->addWidget(vehicle_);
  layout->addWidget(gamepad_);
  layout->addWidget(stop_);
  layout->addWidget(keys);

  // Vehicle settings: sent when changed, each answered by the vehicle (applied or why not).
  auto* settings = new QGroupBox(tr("Vehicle settings"), this);
  auto* settings_layout = new QVBoxLayout(settings);
  lasers_ = new QCheckBox(tr("Lasers on"), settings);
  lasers_->setObjectName("pilot_lasers");
  lasers_->setChecked(true);
  lasers_->setFocusPolicy(Qt::NoFocus);
  lasers_->setToolTip(tr("Both laser-line generators (setting 'lasers')"));
  auto* exposure_row = new QHBoxLayout;
  exposure_row->addWidget(new QLabel(tr("Forward exposure"), settings));
  exposure_ = new QDoubleSpinBox(settings);
  exposure_->setObjectName("pilot_exposure");
  exposure_->setRange(0.05, 20.0);
  exposure_->setDecimals(2);
  exposure_->setSingleStep(0.25);
  exposure_->setValue(1.0);
  exposure_->setSuffix(tr(" x"));
  exposure_->setToolTip(tr("Relative to the camera's nominal exposure (setting 'forward_camera.exposure')"));
  exposure_apply_ = new QPushButton(tr("Set"), settings);
  exposure_apply_->setObjectName("pilot_exposure_set");
  exposure_apply_->setFocusPolicy(Qt::NoFocus);
  exposure_row->addWidget(exposure_, 1);
  exposure_row->addWidget(exposure_apply_);
  setting_ = wrapped(settings, "pilot_setting");
  settings_layout->addWidget(lasers_);
  settings_layout->addLayout(exposure_row);
  settings_layout->addWidget(setting_);
  layout->addWidget(settings);
  layout->addStretch(1);
  connect(lasers_, &QCheckBox::toggled, this,
          [this](bool on) { pilot_.sendSetting(QStringLiteral("lasers"), on ? QStringLiteral("on") : QStringLiteral("off")); });
  connect(exposure_apply_, &QPushButton::clicked, this, [this] {
    pilot_.sendSetting(QStringLiteral("forward_camera.exposure"), QString::number(exposure_->value(), 'g', 6));
  });
  connect(take_, &QPushButton::clicked, &pilot_, &PilotController::takeRole);
  connect(release_, &QPushButton::clicked, &pilot_, &PilotController::releaseRole);
  connect(stop_, &QPushButton::clicked, &pilot_, &PilotController::stopNow);
  connect(&pilot_, &PilotController::changed, this, &PilotDock::refresh);
  connect(&station_, &StationController::vehicleLinkChanged, this, &PilotDock::refresh);
  refresh();
}

QString PilotDock::roleText() const { return role_->text(); }
QString PilotDock::commandText() const { return command_->text(); }
QString PilotDock::ackText() const { return ack_->text(); }
QString PilotDock::vehicleText() const { return vehicle_->text(); }
QString PilotDock::enableText() const { return enable_->text(); }
QString PilotDock::settingText() const { return setting_->text(); }

void PilotDock::refresh() {
  net::VehicleLink* link = station_.vehicleLink();
  gamepad_->setText(tr("Gamepad: %1").arg(pilot_.gamepad().description()));
  answer_->setText(pilot_.lastRoleAnswer());
  answer_->setVisible(!pilot_.lastRoleAnswer().isEmpty());
  setting_->setText(pilot_.lastSettingAnswer());
  setting_->setVisible(!pilot_.lastSettingAnswer().isEmpty());
  const std::optional<bool> accepted = pilot_.lastSettingAccepted();
  setting_->setStyleSheet(!accepted ? "" : *accepted ? "color: #3fbf5f;" : "color: #e05050; font-weight: bold;");
  if (link == nullptr) {
    role_->setText(tr("No vehicle link: piloting needs a live vehicle (tankside --connect HOST:PORT)."));
    // Hidden rather than only emptied: empty wrapped labels left a gap of several lines.
    for (QLabel* l : {enable_, command_, ack_, vehicle_}) {
      l->clear();
      l->setVisible(false);
    }
    take_->setEnabled(false);
    release_->setEnabled(false);
    for (QWidget* w : std::initializer_list<QWidget*>{lasers_, exposure_, exposure_apply_}) w->setEnabled(false);
    return;
  }
  for (QLabel* l : {enable_, command_, ack_, vehicle_}) l->setVisible(true);
  const net::LinkHealth h = link->health();
  const QString me = QString::fromStdString(link->stationName());
  if (!h.connected) {
    role_->setText(tr("Pilot role: unknown (the link is down)"));
  } else if (h.pilot_role_held) {
    role_->setText(tr("<b style='color:#3fbf5f'>Pilot role: held by this station ('%1')</b>").arg(me));
  } else if (!h.pilot_station.empty()) {
    role_->setText(tr("Pilot role: held by '%1'").arg(QString::fromStdString(h.pilot_station)));
  } else {
    role_->setText(tr("Pilot role: free (the vehicle's own control)"));
  }
  role_->setToolTip(tr("This station is '%1'").arg(me));
  take_->setEnabled(h.connected && !h.pilot_role_held);
  release_->setEnabled(h.pilot_role_held);
  // Settings are the pilot's while someone pilots (the vehicle refuses anyone else's).
  const bool may_set = h.connected && (h.pilot_role_held || h.pilot_station.empty());
  for (QWidget* w : std::initializer_list<QWidget*>{lasers_, exposure_, exposure_apply_}) w->setEnabled(may_set);

  const net::PilotInput& input = pilot_.input();
  if (!pilot_.holdsRole()) {
    enable_->setText(tr("Not piloting: take the pilot role to drive."));
    enable_->setStyleSheet("");
  } else if (input.active()) {
    enable_->setText(tr("ENABLED: the set-point is in force"));
    enable_->setStyleSheet("color: #3fbf5f; font-weight: bold;");
  } else if (input.lastStop() != net::PilotStop::kNone && input.lastStop() != net::PilotStop::kEnableReleased) {
    enable_->setText(tr("STOPPED (%1): zero thrust; press the enable again to drive")
                         .arg(QLatin1String(net::pilotStopName(input.lastStop()))));
    enable_->setStyleSheet("color: #e05050; font-weight: bold;");
  } else {
    enable_->setText(tr("Enable not held: zero thrust"));
    enable_->setStyleSheet("color: #e8b04a;");
  }
  if (const auto sent = pilot_.lastSent(); sent && pilot_.holdsRole()) {
    command_->setText(tr("Sent: %1").arg(setPointText(sent->surge, sent->sway, sent->yaw_rate)));
  } else {
    command_->setText(tr("Sent: nothing"));
  }
  if (h.last_set_point_ack_age_s < 0.0) {
    ack_->setText(tr("Acknowledged: no set-point answered yet"));
  } else if (h.last_set_point_accepted) {
    ack_->setText(tr("Acknowledged %1 s ago (round trip %2 ms)\n%3 accepted, %4 refused")
                      .arg(h.last_set_point_ack_age_s, 0, 'f', 2)
                      .arg(h.last_set_point_round_trip_ms, 0, 'f', 1)
                      .arg(h.set_points_accepted)
                      .arg(h.set_points_refused));
  } else {
    ack_->setText(tr("REFUSED %1 s ago:\n%2").arg(h.last_set_point_ack_age_s, 0, 'f', 2)
                      .arg(QString::fromStdString(h.last_set_point_refusal)));
  }
  if (const auto t = link->telemetry()) {
    // A negative age is the vehicle's "no set-point accepted since the role was taken".
    const QString age = t->command_age_s() < 0.0 ? tr("no command yet")
                                                  : tr("command age %1 s").arg(t->command_age_s(), 0, 'f', 2);
    vehicle_->setText((h.connected ? tr("Vehicle reports: %1, %3\nthrust %2")
                                   : tr("Vehicle reported before the link was lost: %1, %3\nthrust %2"))
                          .arg(QString::fromStdString(t->control()),
                               setPointText(t->surge(), t->sway(), t->yaw_rate()), age));
  } else {
    vehicle_->setText(tr("Vehicle reports: nothing yet"));
  }
}

}  // namespace tankside::gui
