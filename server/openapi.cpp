#include "server/openapi.hpp"

#include "server/version.hpp"

namespace situate::server {

namespace {
// Kept as JSON text so it reads like the document it is; parsed once.
constexpr const char* kOpenApi = R"openapi({
  "openapi": "3.0.3",
  "info": {
    "title": "Situate",
    "version": "set at start from the CMake project",
    "description": "Opportunistic inference for service robots: the task structure, the daily-life inference cycle, orders, reports and the help-recovery protocol. Kiosk tokens may place orders and read kiosk orders; operator tokens may do everything. Every error is {\"error\":{\"code\":..,\"message\":..}}."
  },
  "servers": [{ "url": "/" }],
  "security": [{ "bearer": [] }],
  "paths": {
    "/api/v1/health": {
      "get": {
        "summary": "Liveness and a short status",
        "security": [],
        "responses": { "200": { "description": "Up", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Health" } } } } }
      }
    },
    "/api/v1/state": {
      "get": {
        "summary": "Robot, beliefs, observations, current situation, emotion (operator)",
        "responses": {
          "200": { "description": "The latest snapshot", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/State" } } } },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" }
        }
      }
    },
    "/api/v1/task": {
      "get": {
        "summary": "The task structure and the current situation (operator)",
        "responses": {
          "200": { "description": "Task structure", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/TaskView" } } } },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" }
        }
      }
    },
    "/api/v1/world": {
      "get": {
        "summary": "The world as believed, as observed and, with the simulated robot, as it truly is (operator)",
        "responses": {
          "200": { "description": "World", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/World" } } } },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" }
        }
      }
    },
    "/api/v1/domain": {
      "get": {
        "summary": "The running domain as the pages show it: its places, categories, items with human labels and the catalogue customers may order from (kiosk or operator)",
        "responses": {
          "200": { "description": "Domain", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Domain" } } } },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" }
        }
      }
    },
    "/api/v1/orders": {
      "post": {
        "summary": "Place an order (kiosk or operator); durable when acknowledged",
        "requestBody": { "required": true, "content": { "application/json": { "schema": { "$ref": "#/components/schemas/OrderRequest" } } } },
        "responses": {
          "202": { "description": "Accepted, with its place in the queue", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Order" } } } },
          "400": { "$ref": "#/components/responses/BadRequest" },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "409": { "description": "out_of_stock: the robot believes none is left beyond what the orders ahead will take; said at once, in plain words", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Error" } } } },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "413": { "$ref": "#/components/responses/TooLarge" }
        }
      },
      "get": {
        "summary": "Orders, newest first (a kiosk sees kiosk orders only)",
        "parameters": [
          { "name": "status", "in": "query", "schema": { "type": "string", "enum": ["accepted", "in_progress", "delivered", "failed"] } },
          { "name": "limit", "in": "query", "schema": { "type": "integer", "minimum": 1, "maximum": 1000 } }
        ],
        "responses": {
          "200": { "description": "Orders", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/OrderList" } } } },
          "400": { "$ref": "#/components/responses/BadRequest" },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" }
        }
      }
    },
    "/api/v1/orders/{id}": {
      "get": {
        "summary": "One order; its status ends in delivered or failed",
        "parameters": [{ "$ref": "#/components/parameters/Id" }],
        "responses": {
          "200": { "description": "The order", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Order" } } } },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" },
          "404": { "$ref": "#/components/responses/NotFound" }
        }
      }
    },
    "/api/v1/orders/{id}/cancel": {
      "post": {
        "summary": "Cancel an order still waiting in the queue; it fails with the reason (operator)",
        "parameters": [{ "$ref": "#/components/parameters/Id" }],
        "responses": {
          "200": { "description": "Cancelled", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Order" } } } },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" },
          "404": { "$ref": "#/components/responses/NotFound" },
          "409": { "$ref": "#/components/responses/Conflict" }
        }
      }
    },
    "/api/v1/reports": {
      "post": {
        "summary": "What a human assistant says they placed (operator)",
        "requestBody": { "required": true, "content": { "application/json": { "schema": { "$ref": "#/components/schemas/ReportRequest" } } } },
        "responses": {
          "202": { "description": "Accepted", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Accepted" } } } },
          "400": { "$ref": "#/components/responses/BadRequest" },
          "413": { "$ref": "#/components/responses/TooLarge" },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" }
        }
      }
    },
    "/api/v1/cycles": {
      "get": {
        "summary": "Logged inference cycles, newest first, without their trees (operator)",
        "parameters": [
          { "name": "limit", "in": "query", "schema": { "type": "integer", "minimum": 1, "maximum": 500 } },
          { "name": "before", "in": "query", "description": "Only cycles with a smaller id (paging)", "schema": { "type": "integer", "minimum": 1 } },
          { "name": "run", "in": "query", "schema": { "type": "integer", "minimum": 1 } }
        ],
        "responses": {
          "200": { "description": "Cycles", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/CycleList" } } } },
          "400": { "$ref": "#/components/responses/BadRequest" },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" }
        }
      }
    },
    "/api/v1/cycles/{id}": {
      "get": {
        "summary": "One cycle with its three trees, chosen paths, scores and timings (operator)",
        "parameters": [{ "$ref": "#/components/parameters/Id" }],
        "responses": {
          "200": { "description": "The cycle", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Cycle" } } } },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" },
          "404": { "$ref": "#/components/responses/NotFound" }
        }
      }
    },
    "/api/v1/help": {
      "get": {
        "summary": "Help requests, newest first (operator)",
        "parameters": [{ "name": "status", "in": "query", "schema": { "type": "string", "enum": ["pending", "answered", "expired"] } }],
        "responses": {
          "200": { "description": "Help requests", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/HelpList" } } } },
          "400": { "$ref": "#/components/responses/BadRequest" },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" }
        }
      }
    },
    "/api/v1/help/{id}/answer": {
      "post": {
        "summary": "Answer a pending help request with a ground fact or give_up (operator)",
        "parameters": [{ "$ref": "#/components/parameters/Id" }],
        "requestBody": { "required": true, "content": { "application/json": { "schema": { "$ref": "#/components/schemas/HelpAnswer" } } } },
        "responses": {
          "200": { "description": "Answered", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Help" } } } },
          "400": { "$ref": "#/components/responses/BadRequest" },
          "413": { "$ref": "#/components/responses/TooLarge" },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" },
          "404": { "$ref": "#/components/responses/NotFound" },
          "409": { "$ref": "#/components/responses/Conflict" }
        }
      }
    },
    "/api/v1/reset": {
      "post": {
        "summary": "Start again on a named world (operator); pending orders fail",
        "requestBody": { "required": false, "content": { "application/json": { "schema": { "$ref": "#/components/schemas/ResetRequest" } } } },
        "responses": {
          "202": { "description": "Accepted", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Accepted" } } } },
          "400": { "$ref": "#/components/responses/BadRequest" },
          "413": { "$ref": "#/components/responses/TooLarge" },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" },
          "404": { "$ref": "#/components/responses/NotFound" }
        }
      }
    },
    "/api/v1/emergency-stop": {
      "post": {
        "summary": "Engage (default) or release the emergency stop (operator)",
        "requestBody": { "required": false, "content": { "application/json": { "schema": { "$ref": "#/components/schemas/EmergencyStopRequest" } } } },
        "responses": {
          "200": { "description": "Done", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/EmergencyStop" } } } },
          "400": { "$ref": "#/components/responses/BadRequest" },
          "413": { "$ref": "#/components/responses/TooLarge" },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" }
        }
      }
    },
    "/api/v1/speech": {
      "post": {
        "summary": "What a person said, as transcribed, in the domain's words (kiosk or operator): a request places one order per unit asked for (\"two sodas and a beer\": three orders; at most 10 in one go); a report of what was put or is where (\"I put the beer on shelf one\", \"the cereal is on shelf two\") goes to the robot, from an operator only (403 otherwise); a question (\"where is the soup?\", \"do you have beer?\") is answered from the robot's beliefs and orders nothing; not understood: 422 with the question to ask back, never a guess",
        "requestBody": { "required": true, "content": { "application/json": { "schema": {
          "type": "object", "required": ["text"], "additionalProperties": false,
          "properties": { "text": { "type": "string", "maxLength": 2000, "example": "could I get two sodas and a beer?" } } } } } },
        "responses": {
          "200": { "description": "A question, answered from what the robot believes; nothing ordered or reported", "content": { "application/json": { "schema": {
            "type": "object", "required": ["kind", "meaning", "answer", "orders", "reported"],
            "properties": {
              "kind": { "type": "string", "enum": ["question"] },
              "meaning": { "type": "array", "items": { "type": "string" }, "description": "where(I) per item asked about, what_at(L) per place", "example": ["where(soup)"] },
              "answer": { "type": "string", "example": "I believe the soup is at shelf2." },
              "orders": { "type": "array", "maxItems": 0, "items": { "$ref": "#/components/schemas/Order" } },
              "reported": { "type": "integer", "enum": [0] } } } } } },
          "202": { "description": "A request or a report, understood and acted on", "content": { "application/json": { "schema": {
            "type": "object", "required": ["kind", "meaning", "orders", "reported"],
            "properties": {
              "kind": { "type": "string", "enum": ["request", "report"] },
              "meaning": { "type": "array", "items": { "type": "string" }, "description": "request(I) once per unit, or report(I,L)", "example": ["request(soda)", "request(soda)", "request(beer)"] },
              "orders": { "type": "array", "items": { "$ref": "#/components/schemas/Order" }, "description": "one per request(I), in its order; empty for a report" },
              "reported": { "type": "integer", "description": "how many report(I,L) went to the robot" } } } } } },
          "400": { "$ref": "#/components/responses/BadRequest" },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" },
          "413": { "$ref": "#/components/responses/TooLarge" },
          "422": { "$ref": "#/components/responses/Error" }
        }
      }
    },
    "/api/v1/cycles/cancel": {
      "post": {
        "summary": "Cancel the inference cycle running now, if any (operator); the robot then asks for help",
        "responses": {
          "202": { "description": "Accepted", "content": { "application/json": { "schema": {
            "type": "object", "required": ["running"], "properties": { "running": { "type": "boolean", "description": "whether a step of the robot was running to be cancelled" } } } } } },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" }
        }
      }
    },
    "/api/v1/stream": {
      "get": {
        "summary": "WebSocket of JSON events, each {type, time_ms, run_id, payload}; type is emotion, situation, cycle, order, help or robot (operator; ?token= for browsers)",
        "parameters": [{ "name": "token", "in": "query", "schema": { "type": "string" } }],
        "responses": {
          "101": { "description": "Switching to the WebSocket protocol" },
          "401": { "$ref": "#/components/responses/Unauthorized" },
          "429": { "$ref": "#/components/responses/TooManyRequests" },
          "403": { "$ref": "#/components/responses/Forbidden" },
          "426": { "$ref": "#/components/responses/Error" }
        }
      }
    },
    "/api/v1/openapi.json": {
      "get": {
        "summary": "This document",
        "security": [],
        "responses": { "200": { "description": "OpenAPI 3", "content": { "application/json": { "schema": { "type": "object" } } } } }
      }
    },
    "/metrics": {
      "get": {
        "summary": "Prometheus text format",
        "security": [],
        "responses": { "200": { "description": "Metrics", "content": { "text/plain": { "schema": { "type": "string" } } } } }
      }
    }
  },
  "components": {
    "securitySchemes": { "bearer": { "type": "http", "scheme": "bearer" } },
    "parameters": {
      "Id": { "name": "id", "in": "path", "required": true, "schema": { "type": "integer", "minimum": 1 } }
    },
    "responses": {
      "Error": { "description": "Error", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Error" } } } },
      "BadRequest": { "description": "Malformed or invalid body or query", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Error" } } } },
      "Unauthorized": { "description": "Missing or unknown token", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Error" } } } },
      "Forbidden": { "description": "The token's role may not do this, or the Origin is not allowed", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Error" } } } },
      "NotFound": { "description": "No such resource", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Error" } } } },
      "Conflict": { "description": "Not in a state that allows this", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Error" } } } },
      "TooLarge": { "description": "Body larger than the limit", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Error" } } } },
      "TooManyRequests": { "description": "Too many unknown tokens from this address (limits.bad_tokens_per_minute); Retry-After says when to try again", "content": { "application/json": { "schema": { "$ref": "#/components/schemas/Error" } } } }
    },
    "schemas": {
      "Error": {
        "type": "object", "required": ["error"],
        "properties": {
          "error": {
            "type": "object", "required": ["code", "message"],
            "properties": { "code": { "type": "string" }, "message": { "type": "string" }, "pointer": { "type": "string" } }
          }
        }
      },
      "Health": {
        "type": "object", "required": ["status"],
        "properties": {
          "status": { "type": "string", "enum": ["ok"] }, "version": { "type": "string" }, "robot": { "type": "string" },
          "robot_detail": {
            "type": "object", "description": "The robot link: kind, link (never_seen, alive, lost; in_process without DDS), and for DDS the partition, domain, silence and the simulator's pid and restarts",
            "properties": {
              "kind": { "type": "string" }, "link": { "type": "string" }, "partition": { "type": "string" }, "dds_domain": { "type": "integer" },
              "silence_ms": { "type": "integer" }, "sim_pid": { "type": "integer" }, "sim_restarts": { "type": "integer" }
            }
          },
          "uptime_s": { "type": "number" }, "dm_status": { "type": "string" }, "emergency_stop": { "type": "boolean" },
          "run_id": { "type": "integer" }
        }
      },
      "Placement": {
        "type": "object", "required": ["item", "location"],
        "properties": { "item": { "type": "string" }, "location": { "type": "string" } }
      },
      "Belief": {
        "type": "object", "required": ["item", "at"],
        "properties": { "item": { "type": "string" }, "at": { "type": "string" } }
      },
      "Situation": {
        "type": "object",
        "properties": {
          "status": { "type": "string" }, "mode": { "type": "string" }, "task": { "type": "string" },
          "situation": { "type": "string" }, "kind": { "type": "string" }, "stack": { "type": "array", "items": { "type": "string" } },
          "reason": { "type": "string" }, "cycle": { "type": "integer" }, "plan_step": { "type": "integer" },
          "plan": { "type": "array", "items": { "type": "string" } }
        }
      },
      "State": {
        "type": "object", "required": ["robot", "beliefs", "observations", "situation", "emotion"],
        "properties": {
          "run_id": { "type": "integer" },
          "status": { "type": "string" },
          "emergency_stop": { "type": "boolean" },
          "robot": {
            "type": "object",
            "properties": { "at": { "type": "string" }, "holding": { "type": "object", "additionalProperties": { "type": "string" } }, "kind": { "type": "string" }, "link": { "type": "string" },
              "reactive": { "type": "string", "description": "what stops the robot by itself now: '' (nothing), emergency_stop or obstacle" } }
          },
          "world": { "type": "string" },
          "beliefs": { "type": "array", "items": { "$ref": "#/components/schemas/Belief" } },
          "facts": { "type": "array", "items": { "type": "string" } },
          "report": { "type": "array", "items": { "$ref": "#/components/schemas/Belief" } },
          "observations": { "type": "array", "items": { "type": "object" } },
          "requests": { "type": "array", "items": { "type": "string" } },
          "handed_over": { "type": "array", "items": { "type": "string" }, "description": "items the robot handed over at a hand-over place: they left the world and are believed nowhere" },
          "retracted": { "type": "array", "items": { "type": "string" } },
          "situation": { "$ref": "#/components/schemas/Situation" },
          "emotion": {
            "type": "object", "required": ["emotion", "intensity"],
            "properties": { "emotion": { "type": "string", "enum": ["neutral", "happy", "surprise", "sad", "angry", "fear"] }, "intensity": { "type": "number" } }
          },
          "help": { "type": "object", "nullable": true },
          "steps": { "type": "integer" },
          "cycles": { "type": "integer" },
          "error": { "type": "string" }
        }
      },
      "TaskView": {
        "type": "object", "required": ["task", "current"],
        "properties": { "task": { "type": "object" }, "current": { "$ref": "#/components/schemas/Situation" } }
      },
      "World": {
        "type": "object", "required": ["believed", "observed"],
        "properties": {
          "world": { "type": "string" },
          "believed": { "description": "Where the robot believes each unit is (soda, soda.2, ...)", "type": "array", "items": { "$ref": "#/components/schemas/Belief" } },
          "holding": { "type": "object", "additionalProperties": { "type": "string" } },
          "observed": { "type": "array", "items": { "type": "object" } },
          "true": { "description": "The simulated world's contents, place -> products, once per unit (simulated robot only)", "type": "object", "nullable": true, "additionalProperties": { "type": "array", "items": { "type": "string" } } },
          "handed_over": { "description": "What the simulated robot released at a hand-over place: product -> units that left the world", "type": "object", "additionalProperties": { "type": "integer", "minimum": 0 } },
          "believed_facts": { "description": "What the robot knows besides where items are, as ground terms (puddle(door))", "type": "array", "items": { "type": "string" } },
          "true_facts": { "description": "The simulated world's facts besides the domain's static ones (simulated robot only)", "type": "array", "items": { "type": "string" } },
          "robot_at": { "type": "string" }
        }
      },
      "Domain": {
        "type": "object", "required": ["name", "description", "home", "arms", "places", "categories", "items", "catalogue"],
        "properties": {
          "name": { "type": "string" }, "description": { "type": "string" },
          "home": { "type": "string", "description": "the place where the robot starts and serves customers" },
          "handover": { "type": "array", "items": { "type": "string" }, "description": "the places where what the robot releases leaves the world with a person (the customer point); never a place to fetch from" },
          "arms": { "type": "array", "items": { "type": "string" } },
          "places": { "type": "array", "items": {
            "type": "object", "required": ["id", "position"],
            "properties": { "id": { "type": "string" },
              "position": { "type": "array", "minItems": 2, "maxItems": 2, "items": { "type": "number" }, "description": "[x, y] in the map frame, metres" } } } },
          "categories": { "type": "array", "items": {
            "type": "object", "required": ["id", "place"],
            "properties": { "id": { "type": "string" }, "place": { "type": "string", "description": "where items of the category belong" } } } },
          "items": { "type": "array", "items": { "$ref": "#/components/schemas/DomainItem" } },
          "catalogue": { "type": "array", "items": { "$ref": "#/components/schemas/DomainItem" }, "description": "what customers may order (POST /api/v1/orders refuses the rest)" }
        }
      },
      "DomainItem": {
        "type": "object", "required": ["id", "category", "label"],
        "properties": {
          "id": { "type": "string", "example": "tomato_soup" }, "category": { "type": "string" },
          "label": { "type": "string", "description": "a person's label derived from the id", "example": "Tomato soup" }
        }
      },
      "OrderRequest": {
        "type": "object", "required": ["item"], "additionalProperties": false,
        "properties": { "item": { "type": "string", "pattern": "^[a-z][a-z0-9_-]*$" } }
      },
      "Order": {
        "type": "object", "required": ["id", "status"],
        "properties": {
          "id": { "type": "integer" }, "item": { "type": "string" },
          "status": { "type": "string", "enum": ["accepted", "in_progress", "delivered", "failed"] },
          "reason": { "type": "string" }, "run_id": { "type": "integer" }, "client_role": { "type": "string" }, "client": { "type": "string", "description": "the name of the token that placed it" },
          "created_ms": { "type": "integer" }, "updated_ms": { "type": "integer" },
          "queue": { "$ref": "#/components/schemas/QueuePlace" }
        }
      },
      "QueuePlace": {
        "type": "object", "required": ["position", "ahead"],
        "description": "Present while the order waits or is served: orders are served in the order they came",
        "properties": {
          "position": { "type": "integer", "minimum": 1, "description": "1: being served or next" },
          "ahead": { "type": "integer", "minimum": 0, "description": "orders before it, the one being served included" },
          "serving": { "type": "boolean", "description": "the robot is serving it now" },
          "estimated_wait_s": { "type": "number", "nullable": true, "description": "the deliveries ahead of it timed by the domain's travel and action times (seconds at time scale 1); null when the domain has no delivery to a hand-over place" }
        }
      },
      "OrderList": {
        "type": "object", "required": ["orders"],
        "properties": { "orders": { "type": "array", "items": { "$ref": "#/components/schemas/Order" } } }
      },
      "ReportRequest": {
        "oneOf": [
          { "$ref": "#/components/schemas/Placement" },
          { "type": "object", "required": ["placed"], "properties": { "placed": { "type": "array", "minItems": 1, "items": { "$ref": "#/components/schemas/Placement" } } } }
        ]
      },
      "Accepted": {
        "type": "object", "required": ["accepted"],
        "properties": { "accepted": { "type": "boolean" }, "count": { "type": "integer" }, "world": { "type": "string" } }
      },
      "Cycle": {
        "type": "object", "required": ["id"],
        "properties": {
          "id": { "type": "integer" }, "run_id": { "type": "integer" }, "number": { "type": "integer" }, "started_ms": { "type": "integer" },
          "task": { "type": "string" }, "situation": { "type": "string" }, "trigger": { "type": "string" }, "outcome": { "type": "string" },
          "ok": { "type": "boolean", "description": "outcome is ok" },
          "observation": {}, "chosen": { "type": "object" }, "scores": {}, "timings": {}, "emotions": {}, "trees": {}
        }
      },
      "CycleList": {
        "type": "object", "required": ["cycles"],
        "properties": { "cycles": { "type": "array", "items": { "$ref": "#/components/schemas/Cycle" } } }
      },
      "Help": {
        "type": "object", "required": ["id", "status"],
        "properties": {
          "id": { "type": "integer" }, "run_id": { "type": "integer" }, "request_id": { "type": "integer" },
          "task": { "type": "string" }, "situation": { "type": "string" }, "question": { "type": "string" }, "reason": { "type": "string" },
          "status": { "type": "string", "enum": ["pending", "answered", "expired"] }, "answer": { "type": "string", "nullable": true },
          "created_ms": { "type": "integer" }, "answered_ms": { "type": "integer", "nullable": true },
          "waited_s": { "type": "number", "description": "how long it waited for an answer (so far, while pending)" },
          "expires_in_s": { "type": "number", "description": "while pending with a timeout: the time left before it expires and the order that needed it fails" }
        }
      },
      "HelpList": {
        "type": "object", "required": ["help"],
        "properties": { "help": { "type": "array", "items": { "$ref": "#/components/schemas/Help" } },
                        "timeout_s": { "type": "integer", "description": "help_timeout_s of the configuration; 0: help waits for ever" } }
      },
      "HelpAnswer": {
        "type": "object", "required": ["answer"], "additionalProperties": false,
        "properties": { "answer": { "type": "string", "example": "at(soda,shelf3)" } }
      },
      "ResetRequest": {
        "type": "object", "additionalProperties": false,
        "properties": { "world": { "type": "string", "example": "paper" } }
      },
      "EmergencyStopRequest": {
        "type": "object", "additionalProperties": false,
        "properties": { "engaged": { "type": "boolean" } }
      },
      "EmergencyStop": {
        "type": "object", "required": ["emergency_stop"],
        "properties": { "emergency_stop": { "type": "boolean" } }
      }
    }
  }
})openapi";
}  // namespace

const nlohmann::json& openapi_document() {
  static const nlohmann::json doc = [] {
    nlohmann::json d = nlohmann::json::parse(kOpenApi);
    d["info"]["version"] = std::string(kVersion);  // the CMake project's, not a copy
    return d;
  }();
  return doc;
}

}  // namespace situate::server
