{
  "config": "examples/designs/default.yaml",
  "constraints": {
    "margin": 0.1,
    "max_thrust": 30.0,
    "stability_masses": [
      0.0,
      1.5,
      0.01
    ]
  },
  "design": "default",
  "design_cases_max_thrust": 29.976106589429314,sum": 1.020045322663677,
        "max_thrust": 17.34924708490909,
        "payload_mass": 0.5,
        "scenario": "paper-helix-0.5kg"
      },
      {
        "failed": false,
        "iae": {
          "alpha": 0.17636280614769445,
          "beta": 0.11427999409767559,
          "x": 0.339321963537889,
          "y": 0.44252832967525624,
          "z": 0.2702877454992231
        },
        "iae_sum": 1.3427808389577383,
        "max_thrust": 24.312984159968682,
        "payload_mass": 1.0,
        "scenario": "paper-helix-1kg"
      }
    ],
    "max_spectral_abscissa": -0.56416319467896,
    "max_thrust": 28.26923830177207,
    "stability_margin": 0.56416319467896,
    "total_iae": 9.967337522929993
  },
  "evaluations": 602,
  "iae_reduction": 0.45494306918487437,
  "local_stage": "maximum evaluations reached (5 COBYLA rounds)",
  "objective": {
    "designed": 24.90651251314053,
    "start": 49.46469043820964
  },
  "paper_table2": {
    "cases": [
      {
        "failed": false,
        "iae": {
          "alpha": 0.12212167526331823,
          "beta": 0.12194107276168567,
          "x": 2.8861575070985626,
          "y": 2.886010914021122,
          "z": 1.4166665512928047
        },
        "iae_sum": 7.432897720437493,
        "max_thrust": 17.853493736520978,
        "payload_mass": 0.5,
        "scenario": "paper-p2p-0.5kg"
      },
      {
        "failed": false,
        "iae": {
          "alpha": 0.08671201038585322,
          "beta": 0.0866360584956937,
          "x": 2.578097590295977,
          "y": 2.577870320642826,
          "z": 1.6666663908661368
        },
        "iae_sum": 6.995982370686487,
        "max_thrust": 23.51740943007032,
        "payload_mass": 1.0,
        "scenario": "paper-p2p-1kg"
 *    },
      {
        "failed": false,
        "iae": {
          "alpha": 0.19032051400525146,
          "beta": 0.11165085142546463,
          "x": 0.5287253594237195,
          "y": 0.66826131677744,
          "z": 0.25263308309506555
        },
        "iae_sum": 1.7515911247269411,
        "max_thrust": 16.630469975559038,
        "payload_mass": 0.5,
        "scenario": "paper-helix-0.5kg"
      },
      {
        "failed": false,
        "iae": {
          "alpha": 0.1684280822068116,
          "beta": 0.11274337524159371,
          "x": 0.6010649325607418,
          "y": 0.7214595693377562,
          "z": 0.5026152862671962
        },
        "iae_sum": 2.1063112456140995,
        "max_thrust": 23.502738080718615,
        "payload_mass": 1.0,
        "scenario": "paper-helix-1kg"
      }
    ],
    "max_spectral_abscissa": 1.124100812432971e-15,
    "max_thrust": 23.51740943007032,
    "stability_margin": -1.124100812432971e-15,
    "total_iae": 18.286782461465023
  },
  "schedule": "examples/schedules/designed.yaml",
  "smooth_stage": {
    "h2_cost": 17.82332402601328,
    "h2_cost_start": 30.276511122329293,
    "status": "maximum iterations reached"
  }
}
